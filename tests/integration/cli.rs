//! CLI and study-file tests.
