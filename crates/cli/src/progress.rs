//! Progress of long runs on stderr — only when stderr is a terminal and the run does not
//! print JSON, so piped or scripted output never carries a progress line.
//!
//! The bar ticks on its own thread (indicatif's steady tick): it shows the elapsed time
//! and, when the run has a time limit, the time remaining; the work itself is not slowed
//! by it, and it is cleared before the command prints its result.
//!
//! ```
//! // Not a terminal under `cargo test`: no bar at all.
//! let p = piano_cli::progress::Progress::start("planning", Some(1.0), false);
//! assert!(!p.is_shown());
//! p.finish();
//! ```

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

/// A progress line on stderr, or nothing.
pub struct Progress(Option<ProgressBar>);

/// Whether progress may be shown: stderr is a terminal and stdout is not one JSON object.
pub fn wanted(json: bool) -> bool {
    !json && std::io::stderr().is_terminal()
}

impl Progress {
    /// Starts a progress line for `what` (such as "rrt-star on narrow passage"): a bar
    /// that fills over `time_limit_s` seconds with elapsed and remaining time, or a
    /// spinner with the elapsed time when there is no limit. Nothing when
    /// [`wanted`]`(json)` is false.
    pub fn start(what: &str, time_limit_s: Option<f64>, json: bool) -> Self {
        if !wanted(json) {
            return Progress(None);
        }
        let bar = match time_limit_s.filter(|t| t.is_finite() && *t > 0.0) {
            Some(t) => {
                let bar = ProgressBar::with_draw_target(
                    Some((t * 1000.0).ceil() as u64),
                    ProgressDrawTarget::stderr(),
                );
                bar.set_style(
                    ProgressStyle::with_template(
                        "{spinner} {msg} [{bar:30}] {elapsed_precise} elapsed, {eta} left of the time limit",
                    )
                    .expect("a valid template")
                    .progress_chars("=> "),
                );
                bar
            }
            None => {
                let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
                bar.set_style(
                    ProgressStyle::with_template("{spinner} {msg} {elapsed_precise} elapsed")
                        .expect("a valid template"),
                );
                bar
            }
        };
        bar.set_message(what.to_string());
        bar.enable_steady_tick(Duration::from_millis(100));
        if bar.length().is_some() {
            // The bar's position follows the clock: a thread moves it every tick.
            let b = bar.clone();
            std::thread::spawn(move || {
                let t0 = std::time::Instant::now();
                while !b.is_finished() {
                    b.set_position(t0.elapsed().as_millis() as u64);
                    std::thread::sleep(Duration::from_millis(100));
                }
            });
        }
        Progress(Some(bar))
    }

    /// Whether a progress line is on screen.
    pub fn is_shown(&self) -> bool {
        self.0.is_some()
    }

    /// Replaces the message (for example the best cost or bound found so far).
    pub fn set_message(&self, message: &str) {
        if let Some(b) = &self.0 {
            b.set_message(message.to_string());
        }
    }

    /// Follows a live source while the line is shown: every 200 ms the message becomes
    /// `what` followed by `status()` (such as the planner graph's size and the best cost
    /// so far, read from the planner's recorder). Nothing when no line is shown.
    pub fn watch(&self, what: &str, status: impl Fn() -> String + Send + 'static) {
        if let Some(b) = &self.0 {
            let (b, what) = (b.clone(), what.to_string());
            std::thread::spawn(move || {
                while !b.is_finished() {
                    b.set_message(format!("{what}: {}", status()));
                    std::thread::sleep(Duration::from_millis(200));
                }
            });
        }
    }

    /// Clears the line; the command's own output follows on a clean line.
    pub fn finish(self) {
        if let Some(b) = self.0 {
            b.finish_and_clear();
        }
    }
}
