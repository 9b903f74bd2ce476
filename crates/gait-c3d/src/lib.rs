//! gait-c3d
