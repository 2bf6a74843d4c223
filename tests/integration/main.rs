//! The one integration-test binary (mdBook style): modules per area, fixtures in tests/fixtures.

mod cli;
mod physics;
mod studies;
