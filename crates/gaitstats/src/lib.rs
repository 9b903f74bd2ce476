//! gaitstats
