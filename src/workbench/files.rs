//! Files of the workbench: atomic saves, scenario open/save, CSV export, .fis/.fll import and
//! export, the persisted settings and the recovery file.

use super::App;
use crate::fuzzy::Fis;
use crate::model::NJ;
use crate::scenario::Scenario;
use crate::scene::Camera;
use crate::sim::{Balance, Recording};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename, so a
/// crash never leaves a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "file".into());
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}

/// The recording as CSV: time, balance, ZMP (actual, reference), CoM, then q, q_ref, Δu_ZMP and
/// Δu_local of the 54 joints, then the scheduled gains.
pub fn recording_csv(rec: &Recording) -> String {
    let mut s =
        String::from("t_s,balance,zmp_x_m,zmp_y_m,zmp_ref_x_m,zmp_ref_y_m,com_x_m,com_y_m,com_z_m");
    for p in ["q", "q_ref", "du_zmp", "du_local"] {
        for j in 1..=NJ {
            let _ = write!(s, ",{p}{j}");
        }
    }
    for g in &rec.gain_names {
        let _ = write!(s, ",{g}");
    }
    s.push('\n');
    let ng = rec.gain_names.len();
    for i in 0..rec.len() {
        let b = match rec.balance[i] {
            Balance::Kept => "kept",
            Balance::Tipping { .. } => "tipping",
            Balance::Fallen { .. } => "fallen",
            Balance::Diverged { .. } => "diverged",
        };
        let c = rec.com[i].to_array();
        let _ = write!(
            s,
            "{},{b},{},{},{},{},{},{},{}",
            rec.t[i],
            rec.zmp[i][0],
            rec.zmp[i][1],
            rec.zmp_ref[i][0],
            rec.zmp_ref[i][1],
            c[0],
            c[1],
            c[2]
        );
        for x in [&rec.q, &rec.q_ref, &rec.du_zmp, &rec.du_local] {
            for v in Recording::row(x, i) {
                let _ = write!(s, ",{v}");
            }
        }
        if rec.gains.len() >= (i + 1) * ng {
            for v in &rec.gains[i * ng..(i + 1) * ng] {
                let _ = write!(s, ",{v}");
            }
        }
        s.push('\n');
    }
    s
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

    /// Writes the current recording as CSV.
    pub fn export_csv(&mut self, path: &Path) -> bool {
        let Some(r) = &self.run else {
            self.status = "error: nothing recorded".into();
            return false;
        };
        match write_atomic(path, recording_csv(&r.rec).as_bytes()) {
            Ok(()) => {
                self.status = format!("wrote {} ({} samples)", path.display(), r.rec.len());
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
