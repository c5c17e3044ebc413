//! The metrics panel: the outcome, the four controllers' metrics, fork and A/B, screenshot size.

use super::{RED, controller_name, regulator_name};
use crate::scenario::LocalKind;
use crate::sim::Controller;
use crate::workbench::App;
use crate::workbench::ui::View3d;
use egui::{Color32, RichText, Ui};

/// One column of the metrics panel: its values in the order of [`crate::metrics::rows`], or
/// the error that stopped the run.
type Column = Result<Vec<String>, String>;

/// A run's values of the metrics table ([`crate::metrics::rows`], the CLI's table too).
fn metric_rows(m: &crate::metrics::Metrics) -> Vec<String> {
    crate::metrics::rows()
        .iter()
        .map(|r| (r.value)(m))
        .collect()
}

/// The status of the last re-simulation: its time, and what part of it solved a new reference
/// (the first one, and every body or gait edit, includes the semi-inverse solve).
pub fn sim_time_text(sim_ms: f64, reference_ms: Option<f64>) -> String {
    match reference_ms {
        Some(r) => format!(
            "re-simulation: {sim_ms:.0} ms (new reference {r:.0} ms + both regulators; later \
             control edits reuse the reference)"
        ),
        None => format!("re-simulation: {sim_ms:.0} ms (both regulators; reference reused)"),
    }
}

/// The metrics panel (right).
pub fn ui(ui: &mut Ui, app: &mut App, view: &View3d) {
    ui.heading("Outcome");
    if let Some(r) = &app.run {
        let c = if r.lost.is_some() || r.error.is_some() {
            RED
        } else {
            Color32::from_rgb(90, 190, 90)
        };
        ui.colored_label(c, format!("{}: {}", regulator_name(r.kind), r.outcome()));
    }
    ui.label(sim_time_text(app.last_sim_ms, app.last_reference_ms));
    ui.label(format!(
        "frame: {:.1} ms, 3D: {:.1} ms",
        view.frame_ms, view.render_ms
    ));
    ui.separator();
    four_controllers(ui, app);
    ui.separator();
    fork_and_ab(ui, app);
    ui.separator();
    screenshot_size(ui, app);
}

/// The metrics of baseline, zmp_only, pid and fuzzy side by side, with their outcomes.
fn four_controllers(ui: &mut Ui, app: &mut App) {
    ui.heading("Four controllers");
    // The two extra runs are simulated here, when the panel is shown (not during a drag).
    let ablation = if app.ablation_cached() || !app.in_gesture() {
        app.ablation().cloned()
    } else {
        None
    };
    let (pid, fz) = match (&app.run, &app.other) {
        (Some(a), Some(b)) if a.kind == LocalKind::Pid => (Some(a), Some(b)),
        (Some(a), b) if a.kind == LocalKind::Fuzzy => (b.as_ref(), Some(a)),
        (a, _) => (a.as_ref(), None),
    };
    let rows_p = pid.map(|r| metric_rows(&r.metrics));
    let rows_f = fz.map(|r| metric_rows(&r.metrics));
    let rows_extra: [Option<Column>; 2] = match &ablation {
        Some([b, z]) => [b, z].map(|r| Some(r.as_ref().map(metric_rows).map_err(Clone::clone))),
        None => [None, None],
    };
    let extra_outcome = |k: usize| match &ablation {
        Some(a) => match &a[k] {
            Ok(m) => m.outcome.clone(),
            Err(e) => format!("stopped: {e}"),
        },
        None => "...".into(),
    };
    let outcomes = [
        extra_outcome(0),
        extra_outcome(1),
        pid.map_or("-".into(), |r| r.outcome()),
        fz.map_or("-".into(), |r| r.outcome()),
    ];
    let cols: [(&str, Option<Column>); 4] = [
        (controller_name(Controller::Baseline), rows_extra[0].clone()),
        (controller_name(Controller::ZmpOnly), rows_extra[1].clone()),
        (controller_name(Controller::Pid), rows_p.map(Ok)),
        (controller_name(Controller::Fuzzy), rows_f.map(Ok)),
    ];
    let labels: Vec<String> = crate::metrics::rows().iter().map(|r| r.heading()).collect();
    // All four columns fit the panel's width (360 px by default at 1280×800): fixed column
    // widths (the headings a third of it), every cell wrapped inside its column; the outcome row
    // holds the outcome's first clause and the whole outcomes follow the table.
    let gap = ui.spacing().item_spacing.x;
    let width = ui.available_width();
    let head_w = (0.34 * width).max(80.0);
    let val_w = ((width - head_w - 4.0 * gap) / 4.0).max(30.0);
    let row = |ui: &mut Ui, cells: &[(String, bool)]| {
        ui.horizontal_top(|ui| {
            for (k, (text, strong)) in cells.iter().enumerate() {
                let w = if k == 0 { head_w } else { val_w };
                ui.allocate_ui_with_layout(
                    egui::vec2(w, 0.0),
                    egui::Layout::top_down(egui::Align::LEFT),
                    |ui| {
                        ui.set_width(w);
                        let t = if *strong {
                            RichText::new(text).strong()
                        } else {
                            RichText::new(text)
                        };
                        ui.add(egui::Label::new(t).wrap());
                    },
                );
            }
        });
    };
    let mut head = vec![(String::new(), false)];
    head.extend(cols.iter().map(|(name, _)| (name.to_string(), true)));
    row(ui, &head);
    for (k, label) in labels.iter().enumerate() {
        let mut cells = vec![(label.clone(), false)];
        cells.extend(cols.iter().map(|(_, c)| {
            let v = match c {
                Some(Ok(r)) => r.get(k).map_or("-".into(), Clone::clone),
                Some(Err(_)) => "error".into(),
                None => "...".into(),
            };
            (v, false)
        }));
        row(ui, &cells);
    }
    let mut cells = vec![("outcome".to_string(), false)];
    cells.extend(
        outcomes
            .iter()
            .map(|o| (short_outcome(o).to_string(), false)),
    );
    row(ui, &cells);
    for ((name, _), text) in cols.iter().zip(&outcomes) {
        ui.add(egui::Label::new(format!("{name} run: {text}")).wrap());
    }
    ui.small("baseline: u_ref only; ZMP only: u_ref + Δu_ZMP; PID, fuzzy: + the local regulator");
}

/// The first clause of an outcome ("balance kept", "balance lost at t = 0.31 s"), for a table cell.
pub fn short_outcome(outcome: &str) -> &str {
    outcome.split(';').next().unwrap_or(outcome).trim()
}

/// The fork point and the A/B choices (show, pin, style of the previous run).
fn fork_and_ab(ui: &mut Ui, app: &mut App) {
    ui.heading("Fork and A/B");
    match &app.fork {
        Some((at, _)) => {
            ui.label(format!(
                "edits apply from t = {:.0} ms",
                *at as f64 * app.dt() * 1e3
            ));
            if ui.button("edits apply from t = 0 again").clicked() {
                app.unfork();
            }
        }
        None => {
            if ui
                .button("Apply from here")
                .on_hover_text("later edits take effect at the cursor; the run before it is kept")
                .clicked()
            {
                app.fork_here();
            }
        }
    }
    if ui
        .checkbox(&mut app.show_ghost, "show the previous run (A/B)")
        .changed()
    {
        app.scene_dirty = true;
    }
    ui.checkbox(&mut app.pin_ghost, "keep it (edits no longer replace it)")
        .on_hover_text("compare several edits against one pinned run");
    ui.horizontal(|ui| {
        ui.label("in the 3D view as");
        use crate::scene::BodyStyle;
        for (st, name) in [
            (BodyStyle::Stick, "sticks"),
            (BodyStyle::Ghost, "ghost"),
            (BodyStyle::Hidden, "hidden"),
        ] {
            if ui.radio_value(&mut app.ghost_style, st, name).changed() {
                app.scene_dirty = true;
            }
        }
    });
    if let Some(g) = &app.ghost {
        ui.small(format!(
            "ghost: {}, {}",
            regulator_name(g.kind),
            g.outcome()
        ));
    }
}

/// The size of the 3D view's screenshot.
fn screenshot_size(ui: &mut Ui, app: &mut App) {
    ui.heading("Screenshot size");
    ui.horizontal(|ui| {
        ui.add(
            egui::DragValue::new(&mut app.shot_size.0)
                .range(16..=8192)
                .suffix(" px"),
        );
        ui.label("x");
        ui.add(
            egui::DragValue::new(&mut app.shot_size.1)
                .range(16..=8192)
                .suffix(" px"),
        );
    });
}
