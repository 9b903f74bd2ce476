//! End-to-end tests of `gaitkit simulate`.
