//! The progress bar of the long subcommands.

use ftic_host_sim::report::progress::Progress;
use indicatif::{ProgressBar, ProgressStyle};

/// A progress bar on the terminal (hidden with `--quiet`).
pub struct Bar(ProgressBar);

impl Bar {
    /// A bar drawn with `template`, hidden if `quiet`.
    pub fn new(quiet: bool, template: &str) -> Bar {
        let bar = if quiet {
            ProgressBar::hidden()
        } else {
            ProgressBar::new(0)
        };
        bar.set_style(
            ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Bar(bar)
    }
}

impl Progress for Bar {
    fn start(&self, total: u64) {
        self.0.set_length(total);
    }
    fn advance(&self, n: u64) {
        self.0.inc(n);
    }
    fn finish(&self) {
        self.0.finish_and_clear();
    }
}
