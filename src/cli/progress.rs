//! Progress display on stderr: hidden under `--quiet` and when stderr is not a terminal.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

fn target(quiet: bool) -> ProgressDrawTarget {
    if quiet || !std::io::stderr().is_terminal() {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    }
}

/// A counter for work of unknown size.
pub fn counter(quiet: bool, unit: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(None, target(quiet));
    bar.set_style(
        ProgressStyle::with_template(&format!("{{spinner}} {{human_pos}} {unit} ({{per_sec}})"))
            .expect("valid template"),
    );
    bar
}

/// A bar for `total` items.
pub fn bar(quiet: bool, total: u64, message: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(total), target(quiet));
    bar.set_style(
        ProgressStyle::with_template(&format!(
            "{message} [{{bar:40}}] {{pos}}/{{len}} ({{eta}} left)"
        ))
        .expect("valid template")
        .progress_chars("=> "),
    );
    bar
}
