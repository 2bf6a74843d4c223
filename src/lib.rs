#![warn(missing_docs)]
//! wearwork: probabilistic dynamics of impact-sliding wear tests, after Delaune, de Langre
//! & Phalippou (2000), "A Probabilistic Approach to the Dynamics of Wear Tests",
//! ASME J. Tribology 122.
//!
//! Pipeline: YAML study → modal basis ([`rig`]) → one sample's impact–friction dynamics
//! ([`dynamics`]) → statistics. The commands are the application layer [`app`]; the
//! binary (`src/main.rs`) parses the command line and calls it.

pub mod analysis;
pub mod app;
pub mod dynamics;
pub mod report;
pub mod rig;
pub mod rng;
pub mod runner;
pub mod sampling;
pub mod study;
pub mod units;
