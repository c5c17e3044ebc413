//! The workbench's state, [`App`], independent of any window and of egui: scenario, undo/redo,
//! the cached model and reference, the two runs, the A/B ghost, fork point, cursor, range,
//! playback, layout. Tests drive it directly or through the panels.

use super::engine::{self, Done, Engine, Job, Worker};
use super::files;
pub use super::state::{Layout, Playback, RunResult, SPEEDS, Status, Tab};
use crate::dynamics::Data;
use crate::gait::Reference;
use crate::metrics::Metrics;
use crate::model::Model;
use crate::scenario::Scenario;
use crate::scene::{BodyStyle, Camera, SceneInput, View};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The metrics of the ablation's baseline and zmp_only runs, or their errors.
pub type Ablation = [std::result::Result<Metrics, String>; 2];

/// What the background work calls when an answer is there (the window asks for a frame).
pub type Waker = Arc<dyn Fn() + Send + Sync>;

/// The whole workbench state, independent of any window.
pub struct App {
    /// The scenario being edited.
    pub scenario: Scenario,
    /// The file it came from / is saved to.
    pub path: Option<PathBuf>,
    /// Unsaved edits exist.
    pub dirty: bool,
    undo: Vec<Scenario>,
    redo: Vec<Scenario>,
    /// Scenario before the edit gesture in progress (a drag), for one undo step per gesture.
    gesture_base: Option<Scenario>,
    model: Option<Arc<Model>>,
    reference: Option<Arc<Reference>>,
    /// The re-simulation: model, reference and the runs to resume ([`super::engine`]).
    engine: Arc<Mutex<Engine>>,
    /// The background re-simulation ([`App::go_live`]); None: every edit re-simulates before
    /// it returns (tests, the CLI's screenshot).
    worker: Option<Worker>,
    /// The number of the last re-simulation asked of the worker.
    posted: u64,
    /// The oldest edit whose recording is not shown yet: since when.
    pending_since: Option<Instant>,
    /// Per run shown (the regulator's, the other): the sample its last re-simulation started
    /// from (None: the edit could not change it, it was kept).
    pub resumed_at: [Option<usize>; 2],
    /// The run with the scenario's regulator.
    pub run: Option<RunResult>,
    /// The same scenario with the other regulator (for the metrics comparison).
    pub other: Option<RunResult>,
    /// The metrics of the ablation's two other controllers (baseline, zmp_only) on the current
    /// scenario, computed lazily by [`App::ablation`] (only when the metrics panel asks) and
    /// dropped by every re-simulation; each is an error message when its run failed.
    ablation: Option<Ablation>,
    /// The ablation's runs on their thread (live), started when the edit numbered so was shown.
    ablation_job: Option<(u64, std::thread::JoinHandle<Ablation>)>,
    /// Asks the window for a frame (a background answer is there).
    wake: Option<Waker>,
    /// The previous run (A/B ghost).
    pub ghost: Option<RunResult>,
    /// Show the ghost in the plots and the 3D view.
    pub show_ghost: bool,
    /// How the ghost body is drawn in the 3D view.
    pub ghost_style: BodyStyle,
    /// Edits apply from this sample on (fork), with the run before it kept.
    pub fork: Option<(usize, Scenario)>,
    /// Cursor: sample index into `run`.
    pub cursor: usize,
    /// The selected time range, first and last sample (for the CSV export of a range).
    pub range: (usize, usize),
    /// Keep the ghost: re-simulations do not replace the previous run (A/B against a pinned run).
    pub pin_ghost: bool,
    /// Playback.
    pub play: Playback,
    /// The status line: the last message and its kind.
    pub status: Status,
    /// Time of the last re-simulation, ms (both regulators).
    pub last_sim_ms: f64,
    /// The part of `last_sim_ms` that solved a new reference (the first re-simulation, a body
    /// or gait edit), ms; None when the reference was reused.
    pub last_reference_ms: Option<f64>,
    /// 3D camera.
    pub camera: Camera,
    /// How the camera is chosen: the default framing on the whole run, or the user's
    /// ([`super::framing`]).
    pub framing: super::framing::Framing,
    /// Something changed that the 3D view must redraw.
    pub scene_dirty: bool,
    /// The typed-path field of the file panel.
    pub typed_path: String,
    /// Screenshot size.
    pub shot_size: (u32, u32),
    /// A quit was requested with unsaved edits: ask.
    pub confirm_quit: bool,
    /// The user confirmed quitting.
    pub quit: bool,
    /// An imported system that cannot be the regulator (not two inputs and one output),
    /// shown in the fuzzy editor as far as it can be, not simulated.
    pub fis_view: Option<crate::fuzzy::Fis>,
    /// A recovery file was found at start-up.
    pub recovery_found: Option<PathBuf>,
    /// Screenshot request for the window layer: (width, height, path).
    pub screenshot_request: Option<(u32, u32, PathBuf)>,
    /// The animation export's settings and running job.
    pub animation: super::animate::AnimationExport,
    /// Which fuzzy variable the editor shows (0,1 inputs, 2 output).
    pub fuzzy_var: usize,
    /// Which regulated joint's firing the rule grid shows (index into the local joints).
    pub fuzzy_joint: usize,
    /// Which central tab is shown.
    pub tab: Tab,
    /// Never open a file dialog: Open/Save/Export need the typed path (`HALFSTEP_NO_DIALOG`).
    pub no_dialog: bool,
    /// Where persistent state and the recovery file go (None: nowhere, e.g. in tests).
    pub config_dir: Option<PathBuf>,
    /// Panel and window sizes, persisted between sessions.
    pub layout: Layout,
}

impl App {
    /// A workbench on `sc`, simulated.
    pub fn new(sc: Scenario) -> App {
        let mut app = App {
            scenario: sc,
            path: None,
            dirty: false,
            undo: Vec::new(),
            redo: Vec::new(),
            gesture_base: None,
            model: None,
            reference: None,
            engine: Arc::default(),
            worker: None,
            posted: 0,
            pending_since: None,
            resumed_at: [Some(0); 2],
            run: None,
            other: None,
            ablation: None,
            ablation_job: None,
            wake: None,
            ghost: None,
            show_ghost: true,
            ghost_style: BodyStyle::Stick,
            fork: None,
            cursor: 0,
            range: (0, usize::MAX),
            pin_ghost: false,
            play: Playback {
                playing: false,
                speed: 1.0,
                looping: false,
                t: 0.0,
                stop_at: None,
            },
            status: Status::default(),
            last_sim_ms: 0.0,
            last_reference_ms: None,
            camera: Camera::preset(View::Perspective),
            framing: Default::default(),
            scene_dirty: true,
            typed_path: String::new(),
            shot_size: (1920, 1080),
            confirm_quit: false,
            quit: false,
            fis_view: None,
            recovery_found: None,
            screenshot_request: None,
            animation: Default::default(),
            fuzzy_var: 0,
            fuzzy_joint: 0,
            tab: Tab::View3d,
            no_dialog: false,
            config_dir: None,
            layout: Layout::default(),
        };
        app.resimulate();
        app
    }

    /// Asks to quit: at once when nothing is unsaved, else through the dialog.
    pub fn request_quit(&mut self) {
        if self.dirty {
            self.confirm_quit = true;
        } else {
            self.quit = true;
        }
    }

    /// The paper scenario.
    pub fn paper() -> App {
        App::new(Scenario::paper())
    }

    /// Number of samples of the current run.
    pub fn len(&self) -> usize {
        self.run.as_ref().map_or(0, |r| r.rec.len())
    }

    /// True when there is no recording.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Sample time, s.
    pub fn dt(&self) -> f64 {
        self.scenario.timing.sample_s
    }

    /// Sets the cursor (clamped) and stops nothing.
    pub fn set_cursor(&mut self, i: usize) {
        let i = i.min(self.len().saturating_sub(1));
        if i != self.cursor {
            self.cursor = i;
            self.scene_dirty = true;
        }
        self.play.t = self.cursor as f64 * self.dt();
        self.play.stop_at = None;
    }

    /// The cursor's time, ms.
    pub fn cursor_ms(&self) -> f64 {
        self.cursor as f64 * self.dt() * 1e3
    }

    /// "Run to cursor": plays the half-step from the start and stops at the current cursor.
    pub fn run_to_cursor(&mut self) {
        self.play.stop_at = Some(self.cursor);
        self.play.t = 0.0;
        self.cursor = 0;
        self.scene_dirty = true;
        self.play.playing = true;
    }

    /// Advances playback by `elapsed_s` of wall time; returns whether the cursor moved.
    pub fn tick(&mut self, elapsed_s: f64) -> bool {
        if !self.play.playing || self.is_empty() {
            return false;
        }
        let end = (self.len() - 1) as f64 * self.dt();
        self.play.t += elapsed_s * self.play.speed;
        if self.play.t > end {
            if self.play.looping {
                self.play.t = 0.0;
            } else {
                self.play.t = end;
                self.play.playing = false;
            }
        }
        let mut i = (self.play.t / self.dt()).floor() as usize;
        if let Some(stop) = self.play.stop_at
            && i >= stop
        {
            i = stop;
            self.play.t = stop as f64 * self.dt();
            self.play.playing = false;
            self.play.stop_at = None;
        }
        let moved = i != self.cursor;
        if moved {
            self.cursor = i.min(self.len() - 1);
            self.scene_dirty = true;
        }
        moved
    }

    /// The model (built on the first simulation).
    pub fn model(&self) -> Option<&Model> {
        self.model.as_deref()
    }

    /// Fills `input` with what the 3D view shows at the cursor: the run's actual and reference
    /// bodies, soles, support polygon, ZMP traces and zone, and the previous run (when shown)
    /// in [`App::ghost_style`]. False when there is nothing to show.
    pub fn scene_input_into(&self, data: &mut Data, input: &mut SceneInput) -> bool {
        let Some(run) = &self.run else { return false };
        if run.rec.is_empty() {
            return false;
        }
        crate::pose::scene_input_into(
            &run.model,
            data,
            &run.rec,
            self.cursor,
            self.scenario.control.zone_mm,
            input,
        );
        match self.ghost.as_ref().filter(|_| self.show_ghost) {
            Some(g) if self.ghost_style != BodyStyle::Hidden => {
                crate::pose::previous_into(&g.model, data, &g.rec, self.cursor, input);
                input.previous_style = self.ghost_style;
            }
            _ => {
                input.previous_style = BodyStyle::Hidden;
                input.zmp_previous_trace.clear();
            }
        }
        true
    }

    /// Renders the 3D view at the cursor offscreen at `w × h` px with the current camera (the
    /// default framing for that size while the view follows it) and saves it as a PNG (atomically), on `off`'s device.
    pub fn screenshot_with(
        &self,
        off: &mut crate::render::offscreen::Offscreen,
        w: u32,
        h: u32,
        path: &std::path::Path,
    ) -> crate::Result<()> {
        let model = self
            .model()
            .ok_or_else(|| crate::Error::input("screenshot", "no model"))?;
        let mut input = SceneInput::default();
        if !self.scene_input_into(&mut Data::new(model), &mut input) {
            return Err(crate::Error::input("screenshot", "no recording to show"));
        }
        let scene = crate::scene::build_scene(&input);
        let rgba = off.render_rgba(&scene, &self.shot_camera(w, h), w, h)?;
        let png = crate::render::offscreen::encode_png(w, h, &rgba)?;
        files::write_atomic(path, &png).map_err(|source| crate::Error::Io {
            path: path.display().to_string(),
            source,
        })
    }

    /// [`App::screenshot_with`] on a new headless device; the status line says what happened.
    pub fn screenshot(&mut self, w: u32, h: u32, path: &std::path::Path) -> bool {
        let r = crate::render::offscreen::Offscreen::new()
            .and_then(|mut off| self.screenshot_with(&mut off, w, h, path));
        self.status = match &r {
            Ok(()) => Status::Info(format!("wrote {} ({w}×{h})", path.display())),
            Err(e) => Status::Error(format!("screenshot: {e}")),
        };
        r.is_ok()
    }

    /// A hash of what the reference depends on: body, actuator, gait, ZMP path, the timing's
    /// duration, sample time and substeps, and the base directory (paths in the scenario are
    /// relative to it); None when these cannot be serialised (then nothing is reused).
    #[cfg(test)]
    fn reference_key(sc: &Scenario) -> Option<u64> {
        crate::sweep::reference_key(sc)
    }

    /// The metrics of the baseline (u_ref only) and zmp_only (u_ref + Δu_ZMP) runs of the
    /// current scenario (from the fork point on, like the two regulators' runs), or for each
    /// the message of the error that refused it. Simulated on the first call after a
    /// re-simulation and cached until the next one, so an edit's re-simulation does not pay for
    /// them; None when there is no model yet.
    /// With the background worker ([`App::go_live`]) they run on a thread of their own: None
    /// until [`App::poll`] takes them (and not while an edit's recording is on its way).
    pub fn ablation(&mut self) -> Option<&Ablation> {
        if self.ablation.is_none() {
            let (model, reference) = (self.model.clone()?, self.reference.clone()?);
            let (sc, fork) = (self.scenario.clone(), self.fork.clone());
            let job = move || engine::ablation_of(&model, &reference, &sc, fork.as_ref());
            if self.worker.is_none() {
                self.ablation = Some(job());
            } else if self.ablation_job.is_none() && !self.sim_pending() {
                let wake = self.wake.clone();
                let h = std::thread::spawn(move || {
                    let r = job();
                    if let Some(w) = wake {
                        w();
                    }
                    r
                });
                self.ablation_job = Some((self.posted, h));
            }
        }
        self.ablation.as_ref()
    }

    /// Whether [`App::ablation`] has its runs cached (false: its next call simulates them).
    pub fn ablation_cached(&self) -> bool {
        self.ablation.is_some()
    }

    /// An edit gesture (a drag) is in progress.
    pub fn in_gesture(&self) -> bool {
        self.gesture_base.is_some()
    }

    /// Re-simulates the half-step with the current scenario (both regulators; a control edit
    /// resumes each run where it changes, see [`super::engine`]), keeping the previous run as
    /// the ghost, and waits for it. Returns false (with a status message) when the scenario is
    /// refused.
    pub fn resimulate(&mut self) -> bool {
        if self.worker.is_some() {
            let job = self.job();
            let w = self.worker.as_ref().expect("a worker");
            w.post(job);
            match w.wait() {
                Some(done) => self.apply_done(done),
                None => false,
            }
        } else {
            let t0 = Instant::now();
            let result = self
                .engine
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .simulate(&self.scenario, self.fork.as_ref(), &|| false)
                .and_then(|s| s.ok_or_else(|| "cancelled".to_string()));
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            self.apply_done(Done {
                seq: self.posted,
                result,
                ms,
            })
        }
    }

    fn job(&mut self) -> Job {
        self.posted += 1;
        Job {
            seq: self.posted,
            sc: self.scenario.clone(),
            fork: self.fork.clone(),
        }
    }

    /// Asks for a re-simulation of the current scenario without waiting for it when the
    /// background worker runs ([`App::go_live`]; else as [`App::resimulate`]). A request not
    /// yet started is replaced by this one (only the latest value is simulated); the runs shown
    /// stay until [`App::poll`] takes the answer. False when the scenario is refused (checked
    /// at once).
    pub fn request_resimulation(&mut self) -> bool {
        if self.worker.is_none() {
            return self.resimulate();
        }
        if let Err(e) = self.scenario.validate() {
            self.status = Status::Error(e.to_string());
            return false;
        }
        let job = self.job();
        if let Some(w) = &self.worker {
            w.post(job);
        }
        self.pending_since.get_or_insert_with(Instant::now);
        true
    }

    /// Starts the background re-simulation: from now on edits return at once and their
    /// recordings arrive through [`App::poll`]; `wake` is called when one is ready (the window
    /// asks for a redraw).
    pub fn go_live(&mut self, wake: Option<Waker>) {
        if self.worker.is_none() {
            self.worker = Some(Worker::start(self.engine.clone(), wake.clone()));
            self.wake = wake;
        }
    }

    /// Whether a re-simulation is asked for or running (the runs shown are older than the
    /// scenario).
    pub fn sim_pending(&self) -> bool {
        self.pending_since.is_some()
    }

    /// How long the oldest edit not yet shown has waited, ms (None: the runs shown are the
    /// scenario's).
    pub fn pending_ms(&self) -> Option<f64> {
        self.pending_since.map(|t| t.elapsed().as_secs_f64() * 1e3)
    }

    /// Takes a finished re-simulation, if one is there, and shows it; true when it did.
    pub fn poll(&mut self) -> bool {
        if self
            .ablation_job
            .as_ref()
            .is_some_and(|(_, h)| h.is_finished())
            && let Some((seq, h)) = self.ablation_job.take()
            && let Ok(a) = h.join()
            && seq == self.posted
            && !self.sim_pending()
        {
            self.ablation = Some(a);
        }
        let Some(done) = self.worker.as_ref().and_then(Worker::take) else {
            return false;
        };
        self.apply_done(done);
        true
    }

    /// Waits for every asked re-simulation and shows the last (the tests' synchronous way to
    /// drive a live App); true when one was shown.
    pub fn settle(&mut self) -> bool {
        match self.worker.as_ref().and_then(Worker::wait) {
            Some(done) => {
                self.apply_done(done);
                true
            }
            None => {
                self.pending_since = None;
                false
            }
        }
    }

    /// Shows a finished re-simulation (the previous run becomes the ghost) or its error.
    fn apply_done(&mut self, done: Done) -> bool {
        if done.seq >= self.posted || self.worker.as_ref().is_none_or(|w| !w.pending()) {
            self.pending_since = None;
        } else {
            // A newer edit is on its way: it has waited since about now.
            self.pending_since = Some(Instant::now());
        }
        let sims = match done.result {
            Ok(s) => s,
            Err(e) => {
                self.status = Status::Error(e);
                return false;
            }
        };
        self.model = Some(sims.model);
        self.reference = Some(sims.reference);
        self.resumed_at = sims.resumed_at;
        if let Some(prev) = self.run.take()
            && !(self.pin_ghost && self.ghost.is_some())
        {
            self.ghost = Some(prev);
        }
        self.status = Status::Info(sims.main.outcome());
        self.run = Some(sims.main);
        self.other = sims.other;
        self.ablation = None;
        self.framing.invalidate();
        self.last_sim_ms = done.ms;
        self.last_reference_ms = sims.reference_ms;
        let n = self.len();
        if self.cursor >= n {
            self.cursor = n.saturating_sub(1);
        }
        let last = n.saturating_sub(1);
        self.range = (self.range.0.min(last), self.range.1.min(last));
        self.scene_dirty = true;
        true
    }

    /// Applies an edited scenario: validated and simulated, or refused (the scenario stays as
    /// it was and the status line says why). `gesture` true while a drag is in progress: all
    /// the changes of one gesture make one undo step.
    pub fn apply_edit(&mut self, before: Scenario, gesture: bool) -> bool {
        if self.scenario == before {
            return true;
        }
        let ok = self.request_resimulation();
        if !ok {
            self.scenario = before;
            return false;
        }
        if gesture {
            if self.gesture_base.is_none() {
                self.gesture_base = Some(before);
            }
        } else {
            let base = self.gesture_base.take().unwrap_or(before);
            self.push_undo(base);
        }
        self.dirty = true;
        // A drag writes the recovery file once, when it ends (not on every step).
        if !gesture {
            self.write_recovery();
        }
        true
    }

    /// Ends an edit gesture (pointer released): one undo step for it.
    pub fn end_gesture(&mut self) {
        // The drag's last value is waiting: the older value being simulated is not worth
        // finishing.
        if let Some(w) = &self.worker {
            w.supersede();
        }
        if let Some(base) = self.gesture_base.take()
            && base != self.scenario
        {
            self.push_undo(base);
            self.write_recovery();
        }
    }

    fn push_undo(&mut self, s: Scenario) {
        self.undo.push(s);
        if self.undo.len() > 200 {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Undo steps available.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }
    /// Redo steps available.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Undoes one edit.
    pub fn undo(&mut self) {
        self.end_gesture();
        if let Some(s) = self.undo.pop() {
            let cur = std::mem::replace(&mut self.scenario, s);
            self.redo.push(cur);
            self.dirty = true;
            self.request_resimulation();
        }
    }

    /// Redoes one edit.
    pub fn redo(&mut self) {
        if let Some(s) = self.redo.pop() {
            let cur = std::mem::replace(&mut self.scenario, s);
            self.undo.push(cur);
            self.dirty = true;
            self.request_resimulation();
        }
    }

    /// Replaces the scenario (a file opened): undo history kept, so opening can be undone.
    pub fn replace_scenario(&mut self, sc: Scenario, path: Option<PathBuf>) -> bool {
        let before = std::mem::replace(&mut self.scenario, sc);
        if !self.resimulate() {
            self.scenario = before;
            return false;
        }
        self.push_undo(before);
        self.path = path;
        self.dirty = false;
        self.fork = None;
        self.ghost = None;
        true
    }

    /// Forks at the cursor: later edits apply from here on, the run before it kept.
    pub fn fork_here(&mut self) {
        self.fork = Some((self.cursor, self.scenario.clone()));
        self.status = Status::Info(format!(
            "edits now apply from t = {:.0} ms",
            self.cursor_ms()
        ));
    }

    /// Drops the fork: edits apply from t = 0 again.
    pub fn unfork(&mut self) {
        self.fork = None;
        self.request_resimulation();
    }

    /// Writes the recovery file (unsaved edits), when a config dir is set.
    pub fn write_recovery(&self) {
        if let Some(d) = &self.config_dir {
            let text = self.scenario.to_recovery_toml();
            let _ = files::write_atomic(&d.join("recovery.toml"), text.as_bytes());
        }
    }

    /// Removes the recovery file (after a save or a clean quit).
    pub fn clear_recovery(&self) {
        if let Some(d) = &self.config_dir {
            let _ = std::fs::remove_file(d.join("recovery.toml"));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_is_reused_for_control_edits_and_solved_again_for_body_edits() {
        let sc = Scenario::paper();
        let key = App::reference_key(&sc);
        assert!(key.is_some());
        let mut control = sc.clone();
        control.control.local_pid.kp[0].max += 1.0;
        control.control.zone_mm += 1.0;
        assert_eq!(
            App::reference_key(&control),
            key,
            "control is not part of the key"
        );
        let mut body = sc.clone();
        body.body.mass_kg += 1.0;
        assert_ne!(App::reference_key(&body), key);
        let mut timing = sc.clone();
        timing.timing.sample_s *= 0.5;
        assert_ne!(App::reference_key(&timing), key);

        let mut app = App::new(sc);
        let first = app.reference.clone().expect("a reference");
        app.scenario.control.local_pid.kp[0].max += 1.0;
        assert!(app.resimulate());
        assert!(
            Arc::ptr_eq(&first, app.reference.as_ref().unwrap()),
            "reused"
        );
        app.scenario.body.mass_kg += 1.0;
        assert!(app.resimulate());
        assert!(
            !Arc::ptr_eq(&first, app.reference.as_ref().unwrap()),
            "solved again"
        );
    }
}
