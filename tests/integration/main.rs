//! The one integration-test binary (mdBook style): modules per area, fixtures in tests/fixtures.

mod analysis;
mod cli;
mod physics;
mod runner;
mod studies;
