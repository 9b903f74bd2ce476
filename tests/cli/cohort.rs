//! End-to-end tests of `gaitkit cohort`.
