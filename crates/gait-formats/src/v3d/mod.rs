//! Visual3D ASCII exports: one variable per file, five header rows, one column per trial.
