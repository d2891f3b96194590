//! Progress of `sph run`: a bar on a terminal, a log line every few seconds otherwise (a batch
//! job, a pipe), nothing with `--quiet`; and the Ctrl-C flag, polled after every step.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sph_sim::{Observer, Recorder, SimError, Simulation, StepStats};

use crate::format;
use crate::interrupt::Interrupt;
use crate::report::{self, StageTime};

/// Wall time between two log lines when stderr is not a terminal.
pub const LOG_INTERVAL: Duration = Duration::from_secs(5);

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Display {
    /// A bar on stderr, redrawn at most ten times a second.
    Bar,
    /// A line on stderr at the first step and then every [`LOG_INTERVAL`].
    Log,
    /// Nothing (`--quiet`).
    Silent,
}

impl Display {
    /// The bar where stderr is a terminal, log lines where it is not, nothing when quiet.
    pub fn choose(quiet: bool) -> Self {
        if quiet {
            Display::Silent
        } else if std::io::stderr().is_terminal() {
            Display::Bar
        } else {
            Display::Log
        }
    }
}

/// Wraps the [`Recorder`]: forwards every step and frame, shows progress, keeps per-stage
/// maxima for the verbose report, and stops the run after the step in which Ctrl-C was
/// pressed.
pub struct Progress {
    /// Writes the frames and `stats.csv`.
    pub recorder: Recorder,
    display: Display,
    bar: Option<ProgressBar>,
    end_time: f64,
    start: Instant,
    last_draw: Option<Instant>,
    /// Steps completed.
    pub steps: u64,
    /// Per-stage totals and maxima.
    pub stages: Vec<StageTime>,
    /// Simulated time after the last completed step (s).
    pub last_time: f64,
    interrupt: Interrupt,
    /// Redraws `OUT/preview.png` at every frame (`sph run --preview`).
    pub preview: Option<crate::preview::Preview>,
    /// Reconstructs the surface of every frame (`sph run --surface`).
    pub surface: Option<crate::surface::LiveSurface>,
}

/// Progress bar positions are simulated microseconds.
fn micros(t: f64) -> u64 {
    (t.max(0.0) * 1e6).round() as u64
}

impl Progress {
    /// Progress towards `end_time`, stopping when `interrupt` is raised.
    pub fn new(recorder: Recorder, end_time: f64, display: Display, interrupt: Interrupt) -> Self {
        let bar = (display == Display::Bar).then(|| {
            let bar = ProgressBar::with_draw_target(
                Some(micros(end_time)),
                ProgressDrawTarget::stderr_with_hz(10),
            )
            .with_message(format!("t = 0.000/{end_time:.3} s"));
            let style = ProgressStyle::with_template(
                "[{elapsed_precise}] {bar:24.cyan/blue} {msg}, ETA {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
            bar.set_style(style);
            bar
        });
        Self {
            recorder,
            display,
            bar,
            end_time,
            start: Instant::now(),
            last_draw: None,
            steps: 0,
            stages: Vec::new(),
            last_time: 0.0,
            interrupt,
            preview: None,
            surface: None,
        }
    }

    /// Whether the run was stopped by Ctrl-C.
    pub fn interrupted(&self) -> bool {
        self.interrupt.is_requested()
    }

    fn show(&mut self, time: f64) {
        let interval = match self.display {
            Display::Silent => return,
            Display::Bar => Duration::from_millis(100),
            Display::Log => LOG_INTERVAL,
        };
        let now = Instant::now();
        if self
            .last_draw
            .is_some_and(|t| now.duration_since(t) < interval)
        {
            return;
        }
        self.last_draw = Some(now);
        let elapsed = now.duration_since(self.start);
        let rate = rate(self.steps, elapsed);
        match &self.bar {
            Some(bar) => {
                bar.set_message(format!(
                    "t = {time:.3}/{:.3} s, {rate:.1} steps/s",
                    self.end_time
                ));
                bar.set_position(micros(time));
            }
            None => eprintln!("{}", log_line(time, self.end_time, self.steps, elapsed)),
        }
    }

    /// Removes the bar from the terminal.
    pub fn clear(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

fn rate(steps: u64, elapsed: Duration) -> f64 {
    let s = elapsed.as_secs_f64();
    if s > 0.0 { steps as f64 / s } else { 0.0 }
}

/// A log line: wall time, simulated time, share done, steps per second and the time left at
/// the simulated rate so far, e.g.
/// `[00:00:05] t = 0.120/2.000 s (6.0%), step 84, 16.8 steps/s, ETA 1m 18s`.
pub fn log_line(time: f64, end_time: f64, steps: u64, elapsed: Duration) -> String {
    let s = elapsed.as_secs();
    let done = if end_time > 0.0 { time / end_time } else { 1.0 };
    let eta = if time > 0.0 && done < 1.0 {
        format::duration(Duration::from_secs_f64(
            (elapsed.as_secs_f64() * (end_time - time) / time).min(1e9),
        ))
    } else {
        "0 s".to_string()
    };
    format!(
        "[{:02}:{:02}:{:02}] t = {time:.3}/{end_time:.3} s ({:.1}%), step {steps}, {:.1} \
         steps/s, ETA {eta}",
        s / 3600,
        s / 60 % 60,
        s % 60,
        100.0 * done,
        rate(steps, elapsed)
    )
}

impl Observer for Progress {
    fn on_step(&mut self, sim: &Simulation, stats: &StepStats) -> Result<(), SimError> {
        self.recorder.on_step(sim, stats)?;
        self.steps += 1;
        self.last_time = crate::real(stats.time);
        report::accumulate(&mut self.stages, &stats.stage_seconds);
        self.show(crate::real(stats.time));
        Ok(())
    }

    fn on_frame(&mut self, sim: &Simulation, frame: usize) -> Result<(), SimError> {
        self.recorder.on_frame(sim, frame)?;
        if let Some(surface) = &self.surface {
            surface.update(frame)?;
        }
        match &mut self.preview {
            Some(preview) => preview.update(sim),
            None => Ok(()),
        }
    }

    fn stop_requested(&mut self) -> bool {
        self.interrupt.is_requested()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_line_shows_time_share_rate_and_eta() {
        let line = log_line(0.5, 2.0, 100, Duration::from_secs(10));
        assert_eq!(
            line,
            format!(
                "[00:00:10] t = 0.500/2.000 s (25.0%), step 100, 10.0 steps/s, ETA {}",
                format::duration(Duration::from_secs(30))
            )
        );
        let done = log_line(2.0, 2.0, 400, Duration::from_secs(3725));
        assert!(
            done.starts_with("[01:02:05] t = 2.000/2.000 s (100.0%)"),
            "{done}"
        );
        assert!(done.ends_with("ETA 0 s"), "{done}");
    }
}
