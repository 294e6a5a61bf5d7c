//! SIGINT / SIGTERM during a run: the first asks the driver to stop (it writes what it
//! recorded and a summary saying `interrupted`, and the command exits 128 + signal); a
//! second one of the same kind exits at once.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::flag;
use thermal_creak::driver::{DriverError, Interrupt};

use crate::CliError;

/// Install the handlers; the returned request is set by the first signal.
pub fn install() -> Result<Interrupt, CliError> {
    let stop = Interrupt::new();
    let pending = Arc::new(AtomicBool::new(false));
    for signal in [SIGINT, SIGTERM] {
        // Registered first, so it sees `pending` as the earlier signal left it.
        flag::register_conditional_shutdown(signal, 128 + signal, Arc::clone(&pending))?;
        flag::register(signal, Arc::clone(&pending))?;
        flag::register_usize(signal, stop.cell(), signal as usize)?;
    }
    Ok(stop)
}

/// A driver error as the CLI reports it: an interruption exits `128 + signal`.
pub fn interrupted(stop: &Interrupt, e: DriverError) -> CliError {
    let code = stop.requested().unwrap_or(SIGINT as usize) as i32;
    CliError::Interrupted(code, e.into())
}
