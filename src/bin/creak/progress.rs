//! The progress bar of the long-running subcommands: simulated time, events so far, ETA.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};

/// A progress bar on stderr, shown only on a terminal and without `--quiet`.
pub struct Bar(Option<ProgressBar>);

impl Bar {
    /// A bar labelled `what` (hidden when `quiet` or stderr is not a terminal).
    pub fn new(what: &str, quiet: bool) -> Self {
        if quiet || !std::io::stderr().is_terminal() {
            return Self(None);
        }
        let b = ProgressBar::new(1000);
        b.set_style(
            ProgressStyle::with_template(&format!(
                "{{spinner}} {what} [{{elapsed_precise}}] {{bar:40}} {{msg}} (ETA {{eta}})"
            ))
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Self(Some(b))
    }

    /// Report simulated time `t` of `end` (s) and the events so far.
    pub fn update(&self, t: f64, end: f64, events: usize) {
        if let Some(b) = &self.0 {
            b.set_position((1000.0 * t / end).clamp(0.0, 1000.0) as u64);
            b.set_message(format!("t = {t:.4} / {end} s, {events} events"));
        }
    }

    /// Remove the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}
