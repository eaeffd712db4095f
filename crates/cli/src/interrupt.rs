//! SIGINT, SIGTERM and SIGHUP as a flag: a long command checks it between
//! control steps, stops there and writes what it did.

use crate::error::CliError;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set once the process is asked to stop.
#[derive(Clone)]
pub struct StopFlag(Arc<AtomicBool>);

impl StopFlag {
    /// Installs the signal handler (once per process) and returns its flag.
    pub fn install() -> Result<StopFlag, CliError> {
        let flag = Arc::new(AtomicBool::new(false));
        let raised = Arc::clone(&flag);
        ctrlc::set_handler(move || raised.store(true, Ordering::SeqCst))
            .map_err(CliError::Interrupt)?;
        Ok(StopFlag(flag))
    }

    /// True once a stop was asked for.
    pub fn raised(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}
