//! triceps-sim
