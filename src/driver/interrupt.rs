//! A request to stop a run early, shared with whatever notices it (a signal handler, a
//! user interface): the drivers check it between steps and end the run as
//! `interrupted`, writing everything recorded so far.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// A stop request: `0` while none is pending, otherwise the number of the signal (or any
/// non-zero code) that asked for it. Clones share the request.
///
/// ```
/// use thermal_creak::driver::Interrupt;
/// let stop = Interrupt::new();
/// let handler_side = stop.clone();
/// assert_eq!(stop.requested(), None);
/// handler_side.request(15);
/// assert_eq!(stop.requested(), Some(15));
/// ```
#[derive(Clone, Debug, Default)]
pub struct Interrupt(Arc<AtomicUsize>);

impl Interrupt {
    /// No request pending.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The shared cell, for a signal handler that stores the signal number in it (for
    /// example `signal_hook::flag::register_usize(SIGINT, stop.cell(), SIGINT as usize)`).
    pub fn cell(&self) -> Arc<AtomicUsize> {
        Arc::clone(&self.0)
    }

    /// Ask the run to stop; `code` (non-zero; a signal number) is what
    /// [`Interrupt::requested`] returns.
    pub fn request(&self, code: usize) {
        self.0.store(code.max(1), Ordering::SeqCst);
    }

    /// The pending request's code, if any.
    pub fn requested(&self) -> Option<usize> {
        match self.0.load(Ordering::SeqCst) {
            0 => None,
            code => Some(code),
        }
    }
}

/// Two interrupts are equal when they share one request.
impl PartialEq for Interrupt {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// The name of a signal number for messages (`SIGINT`, `SIGTERM`, else `signal N`).
pub fn signal_name(code: usize) -> String {
    match code {
        1 => "SIGHUP".into(),
        2 => "SIGINT".into(),
        15 => "SIGTERM".into(),
        n => format!("signal {n}"),
    }
}
