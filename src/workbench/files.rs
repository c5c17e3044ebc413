//! Files of the workbench: atomic saves, scenario open/save, CSV export, .fis/.fll import and
//! export, the persisted settings and the recovery file.

use super::App;
use crate::fuzzy::Fis;
use crate::scenario::Scenario;
use crate::scene::Camera;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically ([`crate::io::write_atomic`]), creating its directory
/// first (the config directory may not exist yet).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    crate::io::write_atomic(path, bytes)
}

/// Settings kept between sessions.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// Last scenario file.
    pub last_scenario: Option<PathBuf>,
    /// Camera: target, distance, yaw, pitch, fov, orthographic.
    pub camera: Option<([f64; 3], f64, f64, f64, f64, bool)>,
    /// Window size, logical px.
    pub window: Option<(f64, f64)>,
    /// Central tab.
    pub tab: Option<String>,
    /// Scenario (left) and metrics (right) panel widths, logical px.
    pub panels: Option<(f32, f32)>,
    /// Previous run shown (A/B), and its 3D style ("Stick", "Ghost", "Hidden").
    pub ghost: Option<(bool, String)>,
}

/// The workbench's config directory: `$HALFSTEP_CONFIG_DIR`, else `$XDG_CONFIG_HOME/halfstep`,
/// else `~/.config/halfstep`.
pub fn config_dir() -> Option<PathBuf> {
    if let Some(d) = std::env::var_os("HALFSTEP_CONFIG_DIR") {
        return Some(PathBuf::from(d));
    }
    if let Some(d) = std::env::var_os("XDG_CONFIG_HOME") {
        return Some(PathBuf::from(d).join("halfstep"));
    }
    std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config").join("halfstep"))
}

/// Reads the settings (defaults when absent or unreadable).
pub fn load_settings(dir: &Path) -> Settings {
    std::fs::read_to_string(dir.join("workbench.json"))
        .ok()
        .and_then(|s| serde_json::from_str(&s).ok())
        .unwrap_or_default()
}

impl App {
    /// The settings to persist.
    pub fn settings(&self) -> Settings {
        let c = &self.camera;
        Settings {
            last_scenario: self.path.clone(),
            camera: Some((
                c.target_m,
                c.distance_m,
                c.yaw_rad,
                c.pitch_rad,
                c.fov_y_rad,
                c.orthographic,
            )),
            window: self.layout.window,
            tab: Some(format!("{:?}", self.tab)),
            panels: Some((self.layout.left_px, self.layout.right_px)),
            ghost: Some((self.show_ghost, format!("{:?}", self.ghost_style))),
        }
    }

    /// Applies persisted settings (camera, tab); the last scenario is opened by the caller.
    pub fn apply_settings(&mut self, s: &Settings) {
        if let Some((t, d, y, p, f, o)) = s.camera
            && t.iter().all(|x| x.is_finite())
            && d.is_finite()
            && d > 0.0
        {
            self.camera = Camera {
                target_m: t,
                distance_m: d,
                yaw_rad: y,
                pitch_rad: p.clamp(-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2),
                fov_y_rad: f.clamp(0.1, 2.5),
                orthographic: o,
            };
        }
        if let Some(t) = &s.tab {
            for cand in super::ui::Tab::ALL {
                if format!("{cand:?}") == *t {
                    self.tab = cand;
                }
            }
        }
        let sane = |w: f32| w.is_finite() && (80.0..=2000.0).contains(&w);
        if let Some((l, r)) = s.panels
            && sane(l)
            && sane(r)
        {
            self.layout.left_px = l;
            self.layout.right_px = r;
        }
        if let Some((w, h)) = s.window
            && (200.0..=16384.0).contains(&w)
            && (150.0..=16384.0).contains(&h)
        {
            self.layout.window = Some((w, h));
        }
        if let Some((show, style)) = &s.ghost {
            self.show_ghost = *show;
            if let Ok(st) = style.to_lowercase().parse() {
                self.ghost_style = st;
            }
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
                    self.status = format!("opened {}", path.display());
                    true
                } else {
                    false
                }
            }
            Err(e) => {
                self.status = format!("error: {e}");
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
                self.status = format!("saved {}", path.display());
                true
            }
            Err(e) => {
                self.status = format!("error: saving {}: {e}", path.display());
                false
            }
        }
    }

    /// Writes the current recording as CSV ([`crate::sim::Recording::to_csv`]): every sample, or with
    /// `range_only` the samples of [`App::range`].
    pub fn export_csv(&mut self, path: &Path, range_only: bool) -> bool {
        let Some(r) = &self.run else {
            self.status = "error: nothing recorded".into();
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
                self.status = format!("wrote {} ({n} samples)", path.display());
                true
            }
            Err(e) => {
                self.status = format!("error: {}: {e}", path.display());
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
            self.status = format!("error: {e}");
            return false;
        }
        let v = match toml::Value::try_from(fis) {
            Ok(v) => v,
            Err(e) => {
                self.status = format!("error: {e}");
                return false;
            }
        };
        let before = self.scenario.clone();
        self.scenario.control.fuzzy.inline = Some(v);
        self.apply_edit(before, gesture)
    }

    /// Imports a .fis / .fll file as the fuzzy regulator.
    pub fn import_fis(&mut self, path: &Path) -> bool {
        match Fis::load(path) {
            Ok(f) => self.set_fis(&f, false),
            Err(e) => {
                self.status = format!("error: {e}");
                false
            }
        }
    }

    /// Exports the fuzzy regulator (.fis or .fll by the extension).
    pub fn export_fis(&mut self, path: &Path) -> bool {
        match self.fis().and_then(|f| f.save(path)) {
            Ok(()) => {
                self.status = format!("wrote {}", path.display());
                true
            }
            Err(e) => {
                self.status = format!("error: {e}");
                false
            }
        }
    }
}
