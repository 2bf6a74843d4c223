//! The one integration-test binary (mdBook style): modules per area, fixtures in tests/fixtures.

mod analysis;
mod as_run;
mod bad_studies;
mod calibrate;
mod cli;
mod compare;
mod data;
mod drift;
mod ensemble;
mod expect;
mod faults;
mod fuzz;
mod interrupt;
mod layers;
mod physics;
mod plausible;
mod report;
mod runner;
mod signoff;
mod slurm;
mod stats;
mod studies;
mod support;
mod tables;
mod verdict;
mod whirl;
