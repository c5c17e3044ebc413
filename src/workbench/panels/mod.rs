//! The workbench's panels, one file each, every one a `ui(ui, app)` function drawing from and
//! editing an [`App`] (the egui demo's manner), and the small widgets they share.

pub mod fuzzy;
pub mod metrics;
pub mod plots;
pub mod scenario;
pub mod time;
pub mod top_bar;
pub mod view3d;

use crate::scenario::LocalKind;
use crate::sim::Controller;
use crate::workbench::App;
use egui::{Color32, Ui};
use egui_plot::Legend;

/// Plot legends: small, see-through, in the order the lines were added (NB … PB).
pub(crate) fn legend() -> Legend {
    Legend::default()
        .text_style(egui::TextStyle::Small)
        .background_alpha(0.5)
        .follow_insertion_order(true)
}

/// A local regulator's name as the paper writes it: "PID", "fuzzy".
pub(crate) fn regulator_name(kind: LocalKind) -> &'static str {
    match kind {
        LocalKind::Pid => "PID",
        LocalKind::Fuzzy => "fuzzy",
    }
}

/// A controller's name on screen: the paper's for the two regulators ("PID", "fuzzy"), words
/// for the ablation's two ("baseline", "ZMP only"); the CLI and JSON keep
/// [`Controller::name`].
pub(crate) fn controller_name(c: Controller) -> &'static str {
    match c.local() {
        Some(k) => regulator_name(k),
        None if c == Controller::ZmpOnly => "ZMP only",
        None => "baseline",
    }
}

pub(crate) const RED: Color32 = Color32::from_rgb(230, 80, 70);
pub(crate) const ORANGE: Color32 = Color32::from_rgb(240, 160, 40);

/// One frame at 60 Hz, ms: a recording older than this is said to be.
pub(crate) const FRAME_MS: f64 = 1000.0 / 60.0;

/// While an edit's recording is on its way (the background re-simulation) for more than a
/// frame, says that the plots show the previous one.
pub(crate) fn stale_note(ui: &mut egui::Ui, app: &App) {
    if let Some(ms) = app.pending_ms().filter(|&ms| ms > FRAME_MS) {
        ui.colored_label(
            ORANGE,
            format!("showing the previous recording: the edit's is on its way ({ms:.0} ms)"),
        );
        // Keep the age current until the answer's wake-up.
        ui.ctx()
            .request_repaint_after(std::time::Duration::from_millis(50));
    }
}

pub(crate) fn toggle_play(app: &mut App) {
    if !app.play.playing && app.cursor + 1 >= app.len() {
        app.set_cursor(0);
    }
    app.play.playing = !app.play.playing;
    app.play.t = app.cursor as f64 * app.dt();
}

/// A numeric field with a unit, clamped to `range`. Returns (changed, dragging).
pub(crate) fn num(
    ui: &mut Ui,
    name: &str,
    v: &mut f64,
    range: std::ops::RangeInclusive<f64>,
    speed: f64,
    unit: &str,
) -> (bool, bool) {
    let r = ui.add(
        egui::DragValue::new(v)
            .range(range)
            .speed(speed)
            .suffix(unit)
            .max_decimals(6),
    );
    let val = *v;
    r.widget_info(|| {
        let mut i = egui::WidgetInfo::drag_value(true, val);
        i.label = Some(format!("{name}{unit}"));
        i
    });
    if !v.is_finite() {
        *v = 0.0;
    }
    (r.changed(), r.dragged())
}

pub(crate) fn fmt(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2}")
    } else {
        "-".into()
    }
}
