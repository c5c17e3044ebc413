//! The plain types of the workbench's state: a run's result, the central tab, the status line,
//! playback and the persisted layout (no egui type, like [`super::App`] that holds them).

use crate::metrics::Metrics;
use crate::model::Model;
use crate::scenario::LocalKind;
use crate::sim::{Balance, Recording, outcome_text};
use std::sync::Arc;

/// One simulated half-step.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// Which local regulator ran.
    pub kind: LocalKind,
    /// The model it ran on (poses its samples, also after a body edit).
    pub model: Arc<Model>,
    /// Every sample.
    pub rec: Recording,
    /// The final balance state.
    pub balance: Balance,
    /// Metrics of the run.
    pub metrics: Metrics,
    /// First sample where the ZMP left the zone.
    pub left_zone: Option<usize>,
    /// First sample where balance was lost (tipping, fallen or diverged).
    pub lost: Option<usize>,
    /// First sample where the swing foot reaches the ground: the start of double support
    /// (the run ends there); None when it does not within the half-step.
    pub double_support: Option<usize>,
    /// The planned start of double support: the end of the reference half-step (or where the
    /// reference swing foot reaches the ground, if earlier); None when the run stopped before.
    pub double_support_ref: Option<usize>,
    /// The error that stopped the run early, if any.
    pub error: Option<String>,
}

impl RunResult {
    /// The outcome in words (a walk's: [`Recording::walk_outcome`]).
    pub fn outcome(&self) -> String {
        match &self.error {
            Some(e) => format!("stopped: {e}"),
            None if crate::pose::is_walk(&self.rec) => self.rec.walk_outcome(),
            None => outcome_text(self.balance),
        }
    }

    /// The first sample at or after `t_s` (the last one when none is).
    fn sample_at(&self, t_s: f64) -> usize {
        let t = &self.rec.t;
        t.iter()
            .position(|&x| x >= t_s - 1e-9)
            .unwrap_or(t.len().saturating_sub(1))
    }

    /// A walk's heel strikes: (step, 1-based, whose swing foot landed; its sample). Empty for a
    /// single half-step.
    pub fn heel_strikes(&self) -> Vec<(usize, usize)> {
        if !crate::pose::is_walk(&self.rec) {
            return Vec::new();
        }
        let steps = self.rec.steps.iter().enumerate();
        steps
            .filter_map(|(k, s)| s.touchdown_s.map(|t| (k + 1, self.sample_at(t))))
            .collect()
    }

    /// The sample of a walk's fall ([`Recording::fall`]), if it fell.
    pub fn fall_sample(&self) -> Option<usize> {
        self.rec.fall.as_ref().map(|f| self.sample_at(f.at_s))
    }
}

/// The central tabs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Tab {
    /// The 3D view.
    View3d,
    /// Time plots.
    Plots,
    /// The fuzzy editor.
    Fuzzy,
}

impl Tab {
    /// Every tab.
    pub const ALL: [Tab; 3] = [Tab::View3d, Tab::Plots, Tab::Fuzzy];
    /// The tab's title.
    pub fn label(self) -> &'static str {
        match self {
            Tab::View3d => "3D view",
            Tab::Plots => "Plots",
            Tab::Fuzzy => "Fuzzy editor",
        }
    }
}

/// What the status line says: a message and how serious it is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Status {
    /// Something done or found (an outcome, a file written).
    Info(String),
    /// Something ignored or doubtful (a broken setting); the work goes on.
    Warning(String),
    /// Something refused or failed (an edit out of range, a file that cannot be written).
    Error(String),
}

impl Default for Status {
    fn default() -> Self {
        Status::Info(String::new())
    }
}

impl Status {
    /// The message, without its kind.
    pub fn text(&self) -> &str {
        match self {
            Status::Info(t) | Status::Warning(t) | Status::Error(t) => t,
        }
    }

    /// True for [`Status::Error`].
    pub fn is_error(&self) -> bool {
        matches!(self, Status::Error(_))
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Status::Info(t) => f.write_str(t),
            Status::Warning(t) => write!(f, "warning: {t}"),
            Status::Error(t) => write!(f, "error: {t}"),
        }
    }
}

/// Playback state of the time panel.
#[derive(Clone, Debug)]
pub struct Playback {
    /// Playing.
    pub playing: bool,
    /// Speed factor (1/16 … 4).
    pub speed: f64,
    /// Loop at the end.
    pub looping: bool,
    /// Playback time, s (fractional sample position).
    pub t: f64,
    /// Sample where playback stops ("run to cursor"), if any.
    pub stop_at: Option<usize>,
}

/// The speeds offered.
pub const SPEEDS: [f64; 7] = [1.0 / 16.0, 1.0 / 8.0, 0.25, 0.5, 1.0, 2.0, 4.0];

/// The sizes the user gave the workbench's panels and window (persisted).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    /// Width of the scenario panel (left), logical px.
    pub left_px: f32,
    /// Width of the metrics panel (right), logical px.
    pub right_px: f32,
    /// Window inner size, logical px.
    pub window: Option<(f64, f64)>,
}

impl Default for Layout {
    fn default() -> Self {
        Layout {
            left_px: 330.0,
            right_px: 360.0,
            window: None,
        }
    }
}
