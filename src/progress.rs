//! Progress counters and a cancel flag shared between a long job and whoever watches it (the
//! CLI's progress bar, the app's panels), read and written from any thread. Every layer's long
//! work (roadmap builds, re-pruning, path shortening, design studies) takes a [`Control`]; it
//! sits below them all so that none has to import another's.

/// Progress counters and a cancel flag shared with long stages (read from other threads).
#[derive(Debug, Default)]
pub struct Control {
    /// Set to stop: stages skip their remaining work and the build returns `Cancelled`.
    pub cancel: std::sync::atomic::AtomicBool,
    /// Items done in the current stage.
    pub done: std::sync::atomic::AtomicUsize,
    /// Items in the current stage.
    pub total: std::sync::atomic::AtomicUsize,
}

impl Control {
    /// Whether cancel was asked for.
    pub fn cancelled(&self) -> bool {
        self.cancel.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Ask the stage to stop (it returns its `Cancelled` error at its next check).
    pub fn cancel(&self) {
        self.cancel
            .store(true, std::sync::atomic::Ordering::Relaxed);
    }

    /// Start a stage of `total` items.
    pub fn begin(&self, total: usize) {
        self.done.store(0, std::sync::atomic::Ordering::Relaxed);
        self.total
            .store(total, std::sync::atomic::Ordering::Relaxed);
    }

    /// Set the items done in the current stage.
    pub fn set_done(&self, done: usize) {
        self.done.store(done, std::sync::atomic::Ordering::Relaxed);
    }

    pub(crate) fn tick(&self) {
        self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
}
