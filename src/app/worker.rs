//! Worker threads of the app: the export renderer (a second [`Renderer`] on the app's own
//! device, drawing GIF animations and PNG pictures offscreen and reading them back) and
//! one-shot jobs (roadmap builds, plans). All channels are bounded.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};

use crate::render::{Gpu, Renderer, Scene, View};

/// What the export thread can be asked to do.
pub enum RenderJob {
    /// Animate along the scene's first path into a GIF.
    Gif {
        /// The scene.
        scene: Arc<Scene>,
        /// Output file.
        path: std::path::PathBuf,
        /// Frames.
        frames: usize,
    },
    /// The four views as one PNG.
    Png {
        /// The scene.
        scene: Arc<Scene>,
        /// Output file.
        path: std::path::PathBuf,
        /// Size in pixels.
        size: [u32; 2],
    },
}

/// The export thread.
pub struct RenderWorker {
    /// `None` once dropped (the thread then ends).
    tx: Option<SyncSender<RenderJob>>,
    thread: Option<std::thread::JoinHandle<()>>,
    rx: Receiver<Result<String, String>>,
}

fn run_job(renderer: &mut Renderer, job: RenderJob) -> Result<String, String> {
    match job {
        RenderJob::Gif {
            scene,
            path,
            frames,
        } => crate::render::export::animate(
            renderer,
            &scene,
            View::All,
            960,
            600,
            frames,
            Some(&path),
            None,
            50,
            |_, _| true,
        )
        .map(|rep| format!("GIF: wrote {} ({} frames)", path.display(), rep.frames))
        .map_err(|e| format!("GIF: {e}")),
        RenderJob::Png { scene, path, size } => {
            crate::render::export::render_view(renderer, &scene, View::All, size[0], size[1])
                .and_then(|img| crate::render::export::save_png(&img, &path))
                .map(|()| format!("PNG: wrote {}", path.display()))
                .map_err(|e| format!("PNG: {e}"))
        }
    }
}

impl RenderWorker {
    /// Start the thread with its renderer on `gpu` (the app's device; pipelines are made on
    /// the thread).
    pub fn spawn(gpu: Gpu) -> Self {
        let (tx, job_rx) = sync_channel::<RenderJob>(2);
        let (res_tx, rx) = sync_channel::<Result<String, String>>(2);
        let thread = std::thread::Builder::new()
            .name("fivebar-export".into())
            .spawn(move || {
                let mut renderer = Renderer::new(gpu);
                while let Ok(job) = job_rx.recv() {
                    if res_tx.send(run_job(&mut renderer, job)).is_err() {
                        break;
                    }
                }
            })
            .expect("spawn the export thread");
        Self {
            tx: Some(tx),
            thread: Some(thread),
            rx,
        }
    }

    /// Queue a job; `false` when the queue is full (try again later).
    pub fn try_send(&self, job: RenderJob) -> bool {
        self.tx.as_ref().is_some_and(|tx| tx.try_send(job).is_ok())
    }

    /// A finished export's message, if any.
    pub fn try_recv(&self) -> Option<Result<String, String>> {
        self.rx.try_recv().ok()
    }

    /// Block for the next export's message (tests).
    pub fn recv_timeout(&self, t: std::time::Duration) -> Option<Result<String, String>> {
        self.rx.recv_timeout(t).ok()
    }
}

/// A one-shot job on a named thread with a bounded result channel.
pub struct Job<T> {
    rx: Receiver<T>,
    /// What it is doing, for the UI.
    pub label: String,
}

impl<T: Send + 'static> Job<T> {
    /// Run `f` on a new named thread.
    pub fn spawn(
        name: &str,
        label: impl Into<String>,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> Self {
        let (tx, rx) = sync_channel(1);
        std::thread::Builder::new()
            .name(format!("fivebar-{name}"))
            .spawn(move || {
                let _ = tx.send(f());
            })
            .expect("spawn a worker thread");
        Self {
            rx,
            label: label.into(),
        }
    }

    /// The result, once done.
    pub fn try_take(&self) -> Option<T> {
        self.rx.try_recv().ok()
    }

    /// Block until done (tests, shutdown).
    pub fn wait(&self, t: std::time::Duration) -> Option<T> {
        self.rx.recv_timeout(t).ok()
    }
}

impl Drop for RenderWorker {
    /// Stop the export thread and wait for it, so that no thread is inside the GPU driver
    /// when the process exits (that can crash it): closing the job channel ends its loop, and
    /// closing the result channel unblocks a send in progress.
    fn drop(&mut self) {
        self.tx = None;
        drop(std::mem::replace(&mut self.rx, sync_channel(0).1));
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
