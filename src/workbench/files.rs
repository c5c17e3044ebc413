//! Files of the workbench: atomic saves, scenario open/save, CSV export, .fis/.fll import and
//! export, the persisted settings and the recovery file.

use super::{App, Status, Tab};
use crate::fuzzy::Fis;
use crate::scenario::Scenario;
use crate::scene::{BodyStyle, Camera};
use std::path::Path;

// The pure parse of the settings file, in a file of its own so that the fuzz target
// (`fuzz/`, built without the GUI stack) compiles the same source.
mod settings;
pub use settings::{GhostStyle, Settings, parse_settings};

/// Writes `bytes` to `path` atomically ([`crate::io::write_atomic`]), creating its directory
/// first (the config directory may not exist yet).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    crate::io::write_atomic(path, bytes)
}

/// Reads the settings file of `dir`: defaults when it is absent; what is unreadable, broken or
/// unknown in it is ignored, with one warning for each such thing.
pub fn load_settings(dir: &Path) -> (Settings, Vec<String>) {
    let path = dir.join("workbench.json");
    match std::fs::read_to_string(&path) {
        Ok(text) => parse_settings(&text),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => (Settings::default(), Vec::new()),
        Err(e) => (
            Settings::default(),
            vec![format!("settings {} ignored: {e}", path.display())],
        ),
    }
}

impl App {
    /// The settings to persist.
    pub fn settings(&self) -> Settings {
        let c = &self.camera;
        Settings {
            last_scenario: self.path.clone(),
            camera: (!self.framing.auto).then_some((
                c.target_m,
                c.distance_m,
                c.yaw_rad,
                c.pitch_rad,
                c.fov_y_rad,
                c.orthographic,
            )),
            window: self.layout.window,
            tab: Some(self.tab),
            panels: Some((self.layout.left_px, self.layout.right_px)),
            ghost: Some((self.show_ghost, GhostStyle::of(self.ghost_style))),
        }
    }

    /// Applies persisted settings (camera, tab, panels, window, A/B); the last scenario is
    /// opened by the caller. Values out of range are ignored and the status line warns of them.
    pub fn apply_settings(&mut self, s: &Settings) {
        let mut ignored: Vec<&str> = Vec::new();
        if let Some((t, d, y, p, f, o)) = s.camera {
            if !(t.iter().all(|x| x.is_finite()) && d.is_finite() && d > 0.0) {
                ignored.push("camera");
            } else {
                self.camera = Camera {
                    target_m: t,
                    distance_m: d,
                    yaw_rad: y,
                    pitch_rad: p.clamp(-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2),
                    fov_y_rad: f.clamp(0.1, 2.5),
                    orthographic: o,
                };
                self.framing.auto = false;
            }
        }
        if let Some(t) = s.tab {
            self.tab = t;
        }
        let sane = |w: f32| w.is_finite() && (80.0..=2000.0).contains(&w);
        if let Some((l, r)) = s.panels {
            if sane(l) && sane(r) {
                self.layout.left_px = l;
                self.layout.right_px = r;
            } else {
                ignored.push("panels");
            }
        }
        if let Some((w, h)) = s.window {
            if (200.0..=16384.0).contains(&w) && (150.0..=16384.0).contains(&h) {
                self.layout.window = Some((w, h));
            } else {
                ignored.push("window");
            }
        }
        if let Some((show, style)) = s.ghost {
            self.show_ghost = show;
            self.ghost_style = style.body_style();
        }
        if !ignored.is_empty() {
            self.status = Status::Warning(format!(
                "settings out of range ignored: {}",
                ignored.join(", ")
            ));
        }
    }

    /// Writes the settings file.
    pub fn save_settings(&self) {
        if let Some(d) = &self.config_dir
            && let Ok(j) = serde_json::to_string_pretty(&self.settings())
        {
            let _ = write_atomic(&d.join("workbench.json"), j.as_bytes());
        }
    }

    /// Opens a scenario file.
    pub fn open(&mut self, path: &Path) -> bool {
        match Scenario::load(path) {
            Ok(sc) => {
                if self.replace_scenario(sc, Some(path.to_path_buf())) {
                    self.status = Status::Info(format!("opened {}", path.display()));
                    true
                } else {
                    false
                }
            }
            Err(e) => {
                self.status = Status::Error(e.to_string());
                false
            }
        }
    }

    /// Saves the scenario (atomically) to `path`, which becomes the current file.
    pub fn save_to(&mut self, path: &Path) -> bool {
        match write_atomic(path, self.scenario.to_toml().as_bytes()) {
            Ok(()) => {
                self.path = Some(path.to_path_buf());
                self.dirty = false;
                self.clear_recovery();
                self.status = Status::Info(format!("saved {}", path.display()));
                true
            }
            Err(e) => {
                self.status = Status::Error(format!("saving {}: {e}", path.display()));
                false
            }
        }
    }

    /// Writes the current recording as CSV ([`crate::sim::Recording::to_csv`]): every sample, or with
    /// `range_only` the samples of [`App::range`].
    pub fn export_csv(&mut self, path: &Path, range_only: bool) -> bool {
        let Some(r) = &self.run else {
            self.status = Status::Error("nothing recorded".into());
            return false;
        };
        let range = if range_only {
            let (a, b) = self.range;
            a.min(b)..a.max(b) + 1
        } else {
            0..r.rec.len()
        };
        let range = range.start.min(r.rec.len())..range.end.min(r.rec.len());
        let n = range.len();
        match write_atomic(path, r.rec.to_csv(&self.scenario, range).as_bytes()) {
            Ok(()) => {
                self.status = Status::Info(format!("wrote {} ({n} samples)", path.display()));
                true
            }
            Err(e) => {
                self.status = Status::Error(format!("{}: {e}", path.display()));
                false
            }
        }
    }

    /// The fuzzy system in use.
    pub fn fis(&self) -> crate::Result<Fis> {
        crate::sim::load_fis(&self.scenario)
    }

    /// Sets the fuzzy system inline in the scenario (an edit: validated, re-simulated, undoable).
    pub fn set_fis(&mut self, fis: &Fis, gesture: bool) -> bool {
        if let Err(e) = fis.validate() {
            self.status = Status::Error(e.to_string());
            return false;
        }
        let v = match toml::Value::try_from(fis) {
            Ok(v) => v,
            Err(e) => {
                self.status = Status::Error(e.to_string());
                return false;
            }
        };
        let before = self.scenario.clone();
        self.scenario.control.fuzzy.inline = Some(v);
        self.apply_edit(before, gesture)
    }

    /// Imports a .fis / .fll file as the fuzzy regulator; a system the regulator cannot use
    /// (not two inputs and one output) is opened for viewing instead ([`App::fis_view`]).
    pub fn import_fis(&mut self, path: &Path) -> bool {
        match Fis::load(path) {
            Ok(f) if f.inputs.len() == 2 && f.outputs.len() == 1 => {
                self.fis_view = None;
                self.set_fis(&f, false)
            }
            Ok(f) => {
                self.status = Status::Info(format!(
                    "opened {} to view: {} inputs and {} outputs (the regulator takes 2 and 1), \
                     so it is not simulated",
                    path.display(),
                    f.inputs.len(),
                    f.outputs.len()
                ));
                self.fis_view = Some(f);
                self.tab = Tab::Fuzzy;
                true
            }
            Err(e) => {
                self.status = Status::Error(e.to_string());
                false
            }
        }
    }

    /// Exports the fuzzy regulator (.fis or .fll by the extension).
    pub fn export_fis(&mut self, path: &Path) -> bool {
        match self.fis().and_then(|f| f.save(path)) {
            Ok(()) => {
                self.status = Status::Info(format!("wrote {}", path.display()));
                true
            }
            Err(e) => {
                self.status = Status::Error(e.to_string());
                false
            }
        }
    }
}
