//! Worker threads of the app: the renderer (owns the wgpu device, renders scenes offscreen
//! into images) and one-shot jobs (roadmap builds, plans, exports). All channels are bounded.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};

use crate::render::views::{Layout, compose};
use crate::render::{AdapterChoice, Gpu, Renderer, Scene, View};

/// A frame to render.
pub struct RenderRequest {
    /// Scene version (the app shows only the newest).
    pub version: u64,
    /// What to draw.
    pub scene: Arc<Scene>,
    /// Which view.
    pub view: View,
    /// Size in pixels.
    pub size: [u32; 2],
}

/// A rendered frame or why not.
pub struct RenderResult {
    /// Version of the scene drawn.
    pub version: u64,
    /// The picture and where each view went, or the error.
    pub frame: Result<(image::RgbaImage, Layout), String>,
}

/// What the render thread can be asked to do.
pub enum RenderJob {
    /// Draw one frame.
    Frame(RenderRequest),
    /// Animate along the scene's first path into a GIF.
    Gif {
        /// The scene.
        scene: Arc<Scene>,
        /// Output file.
        path: std::path::PathBuf,
        /// Frames.
        frames: usize,
    },
}

/// The render thread.
pub struct RenderWorker {
    /// `None` once dropped (the thread then ends).
    tx: Option<SyncSender<RenderJob>>,
    thread: Option<std::thread::JoinHandle<()>>,
    rx: Receiver<RenderResult>,
    gif_rx: Receiver<Result<String, String>>,
    /// Adapter description, once known.
    pub adapter: Arc<std::sync::Mutex<String>>,
}

impl RenderWorker {
    /// Start the thread; the adapter is created on it.
    pub fn spawn() -> Self {
        let (tx, job_rx) = sync_channel::<RenderJob>(2);
        let (res_tx, rx) = sync_channel::<RenderResult>(2);
        let (gif_tx, gif_rx) = sync_channel::<Result<String, String>>(1);
        let adapter = Arc::new(std::sync::Mutex::new(String::from("starting…")));
        let adapter_w = adapter.clone();
        let thread = std::thread::Builder::new()
            .name("fivebar-render".into())
            .spawn(move || {
                let mut renderer = match Gpu::headless(AdapterChoice::from_env()) {
                    Ok(gpu) => {
                        *adapter_w.lock().expect("adapter lock") = gpu.describe();
                        Some(Renderer::new(gpu))
                    }
                    Err(e) => {
                        *adapter_w.lock().expect("adapter lock") = format!("no adapter: {e}");
                        None
                    }
                };
                while let Ok(job) = job_rx.recv() {
                    match job {
                        RenderJob::Frame(req) => {
                            let frame = match renderer.as_mut() {
                                None => Err("no GPU adapter (see the status line)".to_string()),
                                Some(r) => {
                                    let (canvas, layout) = compose(
                                        &req.scene,
                                        req.view,
                                        req.size[0],
                                        req.size[1],
                                        r.atlas(),
                                    );
                                    r.render_image(&canvas)
                                        .map(|img| (img, layout))
                                        .map_err(|e| e.to_string())
                                }
                            };
                            if res_tx
                                .send(RenderResult {
                                    version: req.version,
                                    frame,
                                })
                                .is_err()
                            {
                                break;
                            }
                        }
                        RenderJob::Gif {
                            scene,
                            path,
                            frames,
                        } => {
                            let out = match renderer.as_mut() {
                                None => Err("no GPU adapter".to_string()),
                                Some(r) => crate::render::export::animate(
                                    r,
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
                                .map(|rep| {
                                    format!("wrote {} ({} frames)", path.display(), rep.frames)
                                })
                                .map_err(|e| e.to_string()),
                            };
                            let _ = gif_tx.send(out);
                        }
                    }
                }
            })
            .expect("spawn the render thread");
        Self {
            tx: Some(tx),
            thread: Some(thread),
            rx,
            gif_rx,
            adapter,
        }
    }

    /// Queue a job; `false` when the queue is full (try again next frame).
    pub fn try_send(&self, job: RenderJob) -> bool {
        self.tx.as_ref().is_some_and(|tx| tx.try_send(job).is_ok())
    }

    /// A finished frame, if any.
    pub fn try_recv(&self) -> Option<RenderResult> {
        self.rx.try_recv().ok()
    }

    /// Block for the next frame (tests).
    pub fn recv_timeout(&self, t: std::time::Duration) -> Option<RenderResult> {
        self.rx.recv_timeout(t).ok()
    }

    /// A finished GIF export, if any.
    pub fn try_recv_gif(&self) -> Option<Result<String, String>> {
        self.gif_rx.try_recv().ok()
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
    /// Stop the render thread and wait for it, so that its GPU device is released before the
    /// process exits (a thread still inside the driver at exit can crash it): closing the job
    /// channel ends its loop, and closing the result channels unblocks a send in progress.
    fn drop(&mut self) {
        self.tx = None;
        drop(std::mem::replace(&mut self.rx, sync_channel(0).1));
        drop(std::mem::replace(&mut self.gif_rx, sync_channel(0).1));
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
