//! The settings file's types and its pure parse (JSON text in, settings and warnings out).
//!
//! Kept free of the GUI stack and of `crate::` paths (only `super::Tab` and
//! `super::BodyStyle`), so that the fuzz target `settings` (`fuzz/`, core only) compiles this
//! very file with `#[path]`.

use super::{BodyStyle, Tab};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Settings kept between sessions.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// Last scenario file.
    pub last_scenario: Option<PathBuf>,
    /// Camera: target, distance, yaw, pitch, fov, orthographic; only a camera the user moved
    /// (the default framing is computed again at start).
    pub camera: Option<([f64; 3], f64, f64, f64, f64, bool)>,
    /// Window size, logical px.
    pub window: Option<(f64, f64)>,
    /// Central tab.
    pub tab: Option<Tab>,
    /// Scenario (left) and metrics (right) panel widths, logical px.
    pub panels: Option<(f32, f32)>,
    /// Previous run shown (A/B), and its 3D style.
    pub ghost: Option<(bool, GhostStyle)>,
}

/// How the previous run is drawn in the 3D view, as the settings file spells it ("Stick",
/// "Ghost", "Hidden"; the workbench offers these three of [`BodyStyle`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum GhostStyle {
    /// Sticks.
    Stick,
    /// A see-through body.
    Ghost,
    /// Not drawn.
    Hidden,
}

impl GhostStyle {
    /// The style of `b` (a solid body, not offered for the ghost, is saved as sticks).
    pub fn of(b: BodyStyle) -> GhostStyle {
        match b {
            BodyStyle::Ghost => GhostStyle::Ghost,
            BodyStyle::Hidden => GhostStyle::Hidden,
            _ => GhostStyle::Stick,
        }
    }

    /// The body style drawn.
    pub fn body_style(self) -> BodyStyle {
        match self {
            GhostStyle::Stick => BodyStyle::Stick,
            GhostStyle::Ghost => BodyStyle::Ghost,
            GhostStyle::Hidden => BodyStyle::Hidden,
        }
    }
}

/// Parses a settings file (JSON, as `App::save_settings` writes it) field by field: a field
/// that does not parse keeps its default, an unknown one is skipped; each gives a warning.
pub fn parse_settings(text: &str) -> (Settings, Vec<String>) {
    let mut s = Settings::default();
    let map = match serde_json::from_str::<serde_json::Map<String, serde_json::Value>>(text) {
        Ok(m) => m,
        Err(e) => return (s, vec![format!("settings file ignored: {e}")]),
    };
    fn set<T: serde::de::DeserializeOwned>(
        v: serde_json::Value,
        into: &mut T,
    ) -> Result<(), serde_json::Error> {
        *into = serde_json::from_value(v)?;
        Ok(())
    }
    let mut warnings = Vec::new();
    for (k, v) in map {
        let r = match k.as_str() {
            "last_scenario" => set(v, &mut s.last_scenario),
            "camera" => set(v, &mut s.camera),
            "window" => set(v, &mut s.window),
            "tab" => set(v, &mut s.tab),
            "panels" => set(v, &mut s.panels),
            "ghost" => set(v, &mut s.ghost),
            _ => {
                warnings.push(format!("unknown setting `{k}` ignored"));
                continue;
            }
        };
        if let Err(e) = r {
            warnings.push(format!("setting `{k}` ignored: {e}"));
        }
    }
    // A panel width past f32's range reads as infinity, which would be written back as
    // `null` (found by the fuzz target `settings`): refused here, as an unparsable field is.
    if s.panels
        .is_some_and(|(l, r)| !(l.is_finite() && r.is_finite()))
    {
        s.panels = None;
        warnings.push("setting `panels` ignored: not a finite width".into());
    }
    // Warnings quote the file's keys and values: control characters escaped, so that each
    // stays one printable line in the status bar (found by the fuzz target `settings`).
    let warnings = warnings
        .into_iter()
        .map(|w| {
            w.chars()
                .map(|c| {
                    if c.is_control() {
                        c.escape_default().to_string()
                    } else {
                        c.to_string()
                    }
                })
                .collect()
        })
        .collect();
    (s, warnings)
}
