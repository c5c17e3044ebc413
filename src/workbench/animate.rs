//! The workbench's animation export (Files menu): the selected range of the current run, as the
//! 3D view shows it (actual and reference bodies, the previous run when shown, the current
//! camera), written by [`crate::render::animation::export`] — the same frames as `halfstep
//! animate` — on a background thread, so the window stays responsive; the status line counts
//! the frames.

use super::{App, Status};
use crate::render::animation::{self as anim, Clip, Exported, Framing, Spec};
use crate::scene::BodyStyle;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::thread::JoinHandle;

/// The export's settings and the job in progress.
pub struct AnimationExport {
    /// Frame size, px.
    pub size: (u32, u32),
    /// Frames per second.
    pub fps: f64,
    job: Option<Job>,
}

struct Job {
    done: Arc<AtomicUsize>,
    total: usize,
    path: PathBuf,
    handle: JoinHandle<crate::Result<Exported>>,
}

impl Default for AnimationExport {
    fn default() -> Self {
        Self {
            size: (640, 480),
            fps: 25.0,
            job: None,
        }
    }
}

impl AnimationExport {
    /// Whether an export is running.
    pub fn running(&self) -> bool {
        self.job.is_some()
    }
}

impl App {
    /// Starts exporting the selected range ([`App::range`]) of the current run to `path` (`.gif`,
    /// or `.png` for a numbered sequence) at [`AnimationExport::size`] and `fps`, played at the
    /// playback speed, on a background thread. False, with the status saying why, when there is
    /// nothing to export, an export is running or the settings are bad.
    pub fn start_animation_export(&mut self, path: &Path) -> bool {
        match self.animation_job(path) {
            Ok(job) => {
                self.status = Status::Info(format!(
                    "exporting {} frames to {}…",
                    job.total,
                    path.display()
                ));
                self.animation.job = Some(job);
                true
            }
            Err(e) => {
                self.status = Status::Error(format!("animation export: {e}"));
                false
            }
        }
    }

    fn animation_job(&self, path: &Path) -> crate::Result<Job> {
        if self.animation.running() {
            return Err(crate::Error::input(
                "export",
                "an export is running already",
            ));
        }
        let run = self
            .run
            .as_ref()
            .filter(|r| !r.rec.is_empty())
            .ok_or_else(|| crate::Error::input("export", "no recording to export"))?;
        let (w, h) = self.animation.size;
        anim::check_size(w, h)?;
        let fps = self.animation.fps;
        anim::check_output(path)?;
        let last = run.rec.len() - 1;
        let (a, b) = (self.range.0.min(last), self.range.1.min(last));
        let (from, to) = (run.rec.t[a.min(b)], run.rec.t[a.max(b)]);
        let spec = Spec {
            framing: Framing::Camera(self.camera),
            width: w,
            height: h,
            fps,
            times_s: anim::frame_times(from, to, fps, self.play.speed)?,
        };
        let total = spec.times_s.len();
        let (model, rec) = (Arc::clone(&run.model), run.rec.clone());
        let ghost = self
            .ghost
            .as_ref()
            .filter(|_| self.show_ghost && self.ghost_style != BodyStyle::Hidden)
            .map(|g| (Arc::clone(&g.model), g.rec.clone(), self.ghost_style));
        let zone_mm = self.scenario.control.zone_mm;
        let label = format!("{} · {}", self.scenario.name, regulator(run.kind));
        let done = Arc::new(AtomicUsize::new(0));
        let counter = Arc::clone(&done);
        let out = path.to_path_buf();
        let handle = std::thread::spawn(move || {
            let mut off = crate::render::offscreen::Offscreen::new()?;
            let clip = Clip {
                model: &model,
                rec: &rec,
                zone_mm,
                actual_style: BodyStyle::Solid,
                reference_style: BodyStyle::Ghost,
                previous: ghost.as_ref().map(|(m, r, s)| (&**m, r, *s)),
                label,
            };
            anim::export(&mut off, &clip, &spec, &out, &|d, _| {
                counter.store(d, Ordering::Relaxed)
            })
        });
        Ok(Job {
            done,
            total,
            path: path.to_path_buf(),
            handle,
        })
    }

    /// While an export runs: `(frames written, frames)`, and the status line says so. When it
    /// has ended: None, and the status line says what was written or what failed.
    pub fn poll_animation_export(&mut self) -> Option<(usize, usize)> {
        let job = self.animation.job.as_ref()?;
        if !job.handle.is_finished() {
            let d = job.done.load(Ordering::Relaxed);
            self.status = Status::Info(format!(
                "exporting to {}: {d}/{} frames",
                job.path.display(),
                job.total
            ));
            return Some((d, job.total));
        }
        let job = self.animation.job.take()?;
        let r = job
            .handle
            .join()
            .unwrap_or_else(|_| Err(crate::Error::input("export", "the export thread panicked")));
        self.status = match r {
            Ok(e) => Status::Info(format!(
                "wrote {} ({} frames, {}×{}) in {:.1} s",
                job.path.display(),
                e.frames,
                self.animation.size.0,
                self.animation.size.1,
                e.wall_s
            )),
            Err(e) => Status::Error(format!("animation export: {e}")),
        };
        None
    }

    /// Blocks until the running export ends (tests, scripts); true when it succeeded (or none
    /// was running).
    pub fn wait_animation_export(&mut self) -> bool {
        while self.poll_animation_export().is_some() {
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        !self.status.is_error()
    }
}

/// The regulator as the paper writes it.
fn regulator(k: crate::scenario::LocalKind) -> &'static str {
    match k {
        crate::scenario::LocalKind::Pid => "PID",
        crate::scenario::LocalKind::Fuzzy => "fuzzy",
    }
}
