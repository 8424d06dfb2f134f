//! A progress bar on stderr for long library calls that report through [`Control`].

use std::io::{IsTerminal, Write};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use fivebar::roadmap::graph::Control;

/// Run `f` with a [`Control`] whose counters are drawn as a bar on stderr (redrawn in place
/// on a terminal, a line every 10 s otherwise).
pub fn with_progress<T>(label: &str, f: impl FnOnce(&Control) -> T) -> T {
    let control = Arc::new(Control::default());
    let stop = Arc::new(AtomicBool::new(false));
    let (c, s, label_owned) = (control.clone(), stop.clone(), label.to_string());
    let tty = std::io::stderr().is_terminal();
    let painter = std::thread::Builder::new()
        .name("fivebar-progress".into())
        .spawn(move || {
            let mut last_line = Instant::now();
            let mut drawn = false;
            while !s.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(250));
                let (done, total) = (
                    c.done.load(Ordering::Relaxed),
                    c.total.load(Ordering::Relaxed),
                );
                if total == 0 {
                    continue;
                }
                let frac = (done as f64 / total as f64).min(1.0);
                let width = 30;
                let filled = (frac * width as f64).round() as usize;
                let bar = format!(
                    "{label_owned}: [{}{}] {done}/{total}",
                    "#".repeat(filled),
                    "-".repeat(width - filled)
                );
                if tty {
                    eprint!("\r{bar}");
                    let _ = std::io::stderr().flush();
                    drawn = true;
                } else if last_line.elapsed() > Duration::from_secs(10) {
                    eprintln!("{bar}");
                    last_line = Instant::now();
                }
            }
            if drawn {
                eprintln!();
            }
        })
        .expect("spawn the progress thread");
    let out = f(&control);
    stop.store(true, Ordering::Relaxed);
    let _ = painter.join();
    out
}

/// [`fivebar::roadmap::cache::load_or_build`] with stage lines and the progress bar on stderr.
pub fn load_or_build_with_bar(
    design: &fivebar::model::Design,
    options: &fivebar::roadmap::build::BuildOptions,
    cache_dir: &std::path::Path,
) -> Result<
    (
        fivebar::roadmap::cache::CachedRoadmap,
        fivebar::roadmap::cache::Provenance,
    ),
    fivebar::roadmap::build::BuildError,
> {
    with_progress("build", |control| {
        fivebar::roadmap::cache::load_or_build(
            design,
            options,
            cache_dir,
            &mut |line| eprintln!("build: {line}"),
            control,
        )
    })
}
