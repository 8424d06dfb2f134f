//! A progress bar on stderr (indicatif) for long library calls that report through
//! [`Control`], with the calls' stage lines printed above the bar, not into it.

use std::io::IsTerminal;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use fivebar::progress::Control;

/// Prints stage lines above the bar (the bar is cleared, the line written, the bar redrawn).
pub struct Say {
    bar: ProgressBar,
}

impl Say {
    /// One line on stderr.
    pub fn line(&self, text: &str) {
        self.bar.suspend(|| eprintln!("{text}"));
    }
}

/// Run `f` with a [`Control`] whose counters are drawn as a bar on stderr (on a terminal; a
/// plain line every 10 s otherwise, for logs) and a [`Say`] for its stage lines.
pub fn with_progress<T>(label: &str, f: impl FnOnce(&Control, &Say) -> T) -> T {
    let control = Arc::new(Control::default());
    let stop = Arc::new(AtomicBool::new(false));
    let tty = std::io::stderr().is_terminal();
    // Hidden until a stage reports its size (no 0/0 bar between stages).
    let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("{msg}: [{bar:30}] {pos}/{len} ({elapsed}, eta {eta})")
            .expect("a valid template")
            .progress_chars("#>-"),
    );
    bar.set_message(label.to_string());
    let (c, s, b, label_owned) = (
        control.clone(),
        stop.clone(),
        bar.clone(),
        label.to_string(),
    );
    let painter = std::thread::Builder::new()
        .name("fivebar-progress".into())
        .spawn(move || {
            let mut last_line = Instant::now();
            let mut shown_total = 0;
            while !s.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(200));
                let (done, total) = (
                    c.done.load(Ordering::Relaxed),
                    c.total.load(Ordering::Relaxed),
                );
                if total == 0 {
                    continue;
                }
                if total != shown_total {
                    // A new stage: start the bar (and its rate estimate) afresh.
                    if shown_total == 0 && tty {
                        b.set_draw_target(ProgressDrawTarget::stderr());
                    }
                    b.reset();
                    b.set_length(total as u64);
                    shown_total = total;
                }
                b.set_position(done.min(total) as u64);
                if !tty && last_line.elapsed() > Duration::from_secs(10) {
                    eprintln!("{label_owned}: {done}/{total}");
                    last_line = Instant::now();
                }
            }
        })
        .expect("spawn the progress thread");
    let out = f(&control, &Say { bar: bar.clone() });
    stop.store(true, Ordering::Relaxed);
    let _ = painter.join();
    bar.finish_and_clear();
    out
}

/// [`fivebar::roadmap::cache::load_or_build`] with stage lines and the progress bar on stderr.
pub fn load_or_build_with_bar(
    design: &fivebar::model::Design,
    options: &fivebar::roadmap::build::BuildOptions,
    cache_dir: &std::path::Path,
) -> Result<
    (
        fivebar::roadmap::Roadmap,
        fivebar::roadmap::cache::Provenance,
    ),
    fivebar::roadmap::build::BuildError,
> {
    with_progress("build", |control, say| {
        fivebar::roadmap::cache::load_or_build(
            design,
            options,
            cache_dir,
            &mut |line| say.line(&format!("build: {line}")),
            control,
        )
    })
}
