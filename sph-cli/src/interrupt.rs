//! Ctrl-C during `sph run`: the first one lets the current step and its frames finish and ends
//! the run cleanly; a second one stops the program at once.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Exit status of a run stopped by Ctrl-C (128 + SIGINT, the shell's convention).
pub const EXIT_INTERRUPTED: u8 = 130;

/// What a request to stop does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Request {
    /// The first: the run ends after the step in progress.
    Finish,
    /// A repeated one: the program ends now (frames are written atomically, so the ones on
    /// disk stay whole).
    Abort,
}

/// A flag the Ctrl-C handler raises and the run polls after each step.
#[derive(Debug, Clone, Default)]
pub struct Interrupt {
    requested: Arc<AtomicBool>,
}

impl Interrupt {
    /// A flag that nothing raises yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// A flag raised by Ctrl-C (SIGINT); installs the process's one handler.
    pub fn install() -> anyhow::Result<Self> {
        let interrupt = Self::new();
        let handler = interrupt.clone();
        ctrlc::set_handler(move || {
            if handler.request() == Request::Abort {
                eprintln!("\ninterrupted again: stopping now");
                std::process::exit(EXIT_INTERRUPTED.into());
            }
            eprintln!(
                "\ninterrupted: finishing the current step (press Ctrl-C again to stop at once)"
            );
        })
        .map_err(|e| anyhow::anyhow!("cannot install the Ctrl-C handler: {e}"))?;
        Ok(interrupt)
    }

    /// Raises the flag (what Ctrl-C does); says whether this is the first request.
    pub fn request(&self) -> Request {
        if self.requested.swap(true, Ordering::SeqCst) {
            Request::Abort
        } else {
            Request::Finish
        }
    }

    /// Whether a stop was requested.
    pub fn is_requested(&self) -> bool {
        self.requested.load(Ordering::SeqCst)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_request_finishes_the_second_aborts() {
        let flag = Interrupt::new();
        assert!(!flag.is_requested());
        let seen_by_run = flag.clone();
        assert_eq!(flag.request(), Request::Finish);
        assert!(seen_by_run.is_requested());
        assert_eq!(flag.request(), Request::Abort);
        assert!(seen_by_run.is_requested());
    }
}
