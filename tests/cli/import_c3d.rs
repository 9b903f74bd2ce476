//! End-to-end tests of `gaitkit import_c3d`.
