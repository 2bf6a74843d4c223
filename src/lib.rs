//! wearwork: probabilistic dynamics of impact-sliding wear tests, after Delaune, de Langre
//! & Phalippou (2000), "A Probabilistic Approach to the Dynamics of Wear Tests",
//! ASME J. Tribology 122.
//!
//! Pipeline: YAML study → modal basis ([`rig`]) → one sample's impact–friction dynamics
//! ([`dynamics`]) → statistics. The binary (`src/main.rs`) is a thin layer over [`cli`].

pub mod analysis;
pub mod bench;
pub mod calibrate;
pub mod cli;
pub mod dynamics;
pub mod report;
pub mod rig;
pub mod rng;
pub mod runner;
pub mod sampling;
pub mod study;
