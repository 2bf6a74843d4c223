//! Physics verification.
