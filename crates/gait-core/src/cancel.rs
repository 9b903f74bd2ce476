//! A request to stop, polled by the long loops of the libraries (the integrator of
//! a simulation, Monte-Carlo permutations, folder walks and batch imports).
//!
//! A front-end that can be interrupted (the Python package, on Ctrl-C) marks the
//! time it runs library calls with a [`Watch`] and calls [`request`] when the user
//! asks to stop; the loops see [`requested`] within a few milliseconds and return
//! their `Cancelled` error. The request lasts until the last watched call ends. The
//! CLI never requests (the process ends on Ctrl-C), so for it the hook is a relaxed
//! load of a flag that is always false.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);
static WATCHED: AtomicUsize = AtomicUsize::new(0);

/// Whether a stop has been requested (cheap: one relaxed atomic load).
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// Asks every watched library call to stop.
pub fn request() {
    REQUESTED.store(true, Ordering::Relaxed);
}

/// The span of one interruptible library call: while any is alive a [`request`]
/// stands; when the last one ends the request is cleared for the next calls.
#[derive(Debug)]
#[must_use = "the watch ends when dropped"]
pub struct Watch(());

impl Watch {
    /// Starts watching a call.
    pub fn start() -> Watch {
        WATCHED.fetch_add(1, Ordering::SeqCst);
        Watch(())
    }
}

impl Drop for Watch {
    fn drop(&mut self) {
        if WATCHED.fetch_sub(1, Ordering::SeqCst) == 1 {
            REQUESTED.store(false, Ordering::SeqCst);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_request_lasts_until_the_last_watch_ends() {
        let a = Watch::start();
        let b = Watch::start();
        request();
        assert!(requested());
        drop(a);
        assert!(requested());
        drop(b);
        assert!(!requested());
    }
}
