//! The scenario panel: regulator choice, zone, perturbation, Tables 1-2, the fuzzy schedule and
//! scales, body and timing; every edit goes through [`App::apply_edit`].

use super::num;
use crate::model::PAPER_NJ;
use crate::scenario::{LocalKind, Scenario, Schedule, ScheduledPid};
use crate::workbench::App;
use egui::{RichText, Ui};

fn schedule_rows(ui: &mut Ui, id: &str, rows: &mut [Schedule], unit: &str, drag: &mut bool) {
    egui::Grid::new(id).striped(true).show(ui, |ui| {
        for h in ["joints", "min", "max", "inc", "dec", "initial"] {
            ui.label(RichText::new(h).strong());
        }
        ui.end_row();
        for r in rows.iter_mut() {
            let j: Vec<String> = r.joints.iter().map(|j| j.to_string()).collect();
            let j = j.join(",");
            ui.label(&j);
            let fields = [
                ("min", &mut r.min),
                ("max", &mut r.max),
                ("inc", &mut r.inc),
                ("dec", &mut r.dec),
                ("initial", &mut r.initial),
            ];
            for (f, v) in fields {
                let (_, d) = num(ui, &format!("{id} {j} {f}"), v, -1e6..=1e6, 0.001, unit);
                *drag |= d;
            }
            ui.end_row();
        }
    });
}

fn pid_table(ui: &mut Ui, id: &str, pid: &mut ScheduledPid, unit: &str, drag: &mut bool) {
    for (name, rows) in [
        ("kp", &mut pid.kp),
        ("ki", &mut pid.ki),
        ("kd", &mut pid.kd),
    ] {
        ui.label(RichText::new(name).italics());
        schedule_rows(ui, &format!("{id} {name}"), rows, unit, drag);
    }
}

/// The most half-steps the panel's field offers (the scenario file allows more).
pub const MAX_STEPS: usize = 20;

/// The scenario panel (left).
pub fn ui(ui: &mut Ui, app: &mut App) {
    let before = app.scenario.clone();
    let mut drag = false;
    // The model's joint count (a robot's, once built; the built-in body's before).
    let nv = app.model().map_or(PAPER_NJ, |m| m.nv());
    let sc = &mut app.scenario;
    ui.heading("Scenario");
    ui.horizontal(|ui| {
        ui.label("local regulator");
        ui.radio_value(&mut sc.control.local, LocalKind::Pid, "PID");
        ui.radio_value(&mut sc.control.local, LocalKind::Fuzzy, "Fuzzy");
    });
    ui.horizontal(|ui| {
        ui.label("zone half-width");
        drag |= num(
            ui,
            "zone half-width",
            &mut sc.control.zone_mm,
            0.0..=200.0,
            0.1,
            " mm",
        )
        .1;
    });
    perturbation(ui, sc, nv, &mut drag);
    egui::CollapsingHeader::new("Table 1: ZMP PID (Δu per mm)")
        .default_open(true)
        .show(ui, |ui| {
            pid_table(ui, "Table 1", &mut sc.control.zmp_pid, "", &mut drag)
        });
    egui::CollapsingHeader::new("Table 2: local PID (Δu per rad)")
        .default_open(false)
        .show(ui, |ui| {
            pid_table(ui, "Table 2", &mut sc.control.local_pid, "", &mut drag)
        });
    fuzzy_scales(ui, sc, &mut drag);
    body_and_timing(ui, sc, &mut drag);
    if app.scenario != before {
        app.apply_edit(before, drag);
    }
}

/// The perturbation: an offset per joint, added and removed.
fn perturbation(ui: &mut Ui, sc: &mut Scenario, nv: usize, drag: &mut bool) {
    egui::CollapsingHeader::new("Perturbation")
        .default_open(true)
        .show(ui, |ui| {
            egui::Grid::new("pert").show(ui, |ui| {
                let keys: Vec<String> = sc.perturbation.offsets_deg.keys().cloned().collect();
                for k in keys {
                    ui.label(format!("joint {k}"));
                    if let Some(v) = sc.perturbation.offsets_deg.get_mut(&k) {
                        *drag |= num(
                            ui,
                            &format!("offset joint {k}"),
                            v,
                            -90.0..=90.0,
                            0.1,
                            " deg",
                        )
                        .1;
                    }
                    if ui.small_button("x").on_hover_text("remove").clicked() {
                        sc.perturbation.offsets_deg.remove(&k);
                    }
                    ui.end_row();
                }
            });
            ui.horizontal(|ui| {
                let id = ui.make_persistent_id("newjoint");
                let mut j: usize = ui.data_mut(|d| *d.get_temp_mut_or(id, 7usize));
                ui.add(egui::DragValue::new(&mut j).range(1..=nv).prefix("joint "));
                ui.data_mut(|d| d.insert_temp(id, j));
                if ui.button("add offset").clicked() {
                    sc.perturbation
                        .offsets_deg
                        .entry(j.to_string())
                        .or_insert(1.0);
                }
            });
        });
}

/// The fuzzy regulator's k_fuzzy schedule and its input and output scales.
fn fuzzy_scales(ui: &mut Ui, sc: &mut Scenario, drag: &mut bool) {
    egui::CollapsingHeader::new("Fuzzy: k_fuzzy schedule and scales")
        .default_open(false)
        .show(ui, |ui| {
            let f = &mut sc.control.fuzzy;
            schedule_rows(ui, "kf", std::slice::from_mut(&mut f.k_fuzzy), "", drag);
            egui::Grid::new("scales").show(ui, |ui| {
                ui.label("error scale");
                *drag |= num(
                    ui,
                    "error scale",
                    &mut f.error_scale,
                    -1e6..=1e6,
                    0.01,
                    " /rad",
                )
                .1;
                ui.end_row();
                ui.label("error-change scale");
                *drag |= num(
                    ui,
                    "error-change scale",
                    &mut f.error_change_scale,
                    -1e6..=1e6,
                    0.01,
                    " /rad",
                )
                .1;
                ui.end_row();
                ui.label("output scale");
                *drag |= num(
                    ui,
                    "output scale factor",
                    &mut f.output_scale,
                    -1e6..=1e6,
                    0.01,
                    "",
                )
                .1;
                ui.end_row();
            });
        });
}

/// Body mass and height, duration, sample time, half-steps to walk, the touch-down end.
fn body_and_timing(ui: &mut Ui, sc: &mut Scenario, drag: &mut bool) {
    egui::CollapsingHeader::new("Body and timing")
        .default_open(false)
        .show(ui, |ui| {
            egui::Grid::new("body").show(ui, |ui| {
                ui.label("mass");
                *drag |= num(ui, "mass", &mut sc.body.mass_kg, 20.0..=200.0, 0.5, " kg").1;
                ui.end_row();
                ui.label("height");
                *drag |= num(ui, "height", &mut sc.body.height_m, 1.0..=2.3, 0.01, " m").1;
                ui.end_row();
                ui.label("duration");
                *drag |= num(
                    ui,
                    "duration",
                    &mut sc.timing.duration_s,
                    0.1..=5.0,
                    0.01,
                    " s",
                )
                .1;
                ui.end_row();
                ui.label("sample time");
                let mut ms = sc.timing.sample_s * 1e3;
                *drag |= num(ui, "sample time", &mut ms, 1.0..=100.0, 0.1, " ms").1;
                sc.timing.sample_s = ms * 1e-3;
                ui.end_row();
                ui.label("half-steps");
                let steps = sc.timing.steps;
                let r = ui
                    .add(egui::DragValue::new(&mut sc.timing.steps).range(1..=MAX_STEPS))
                    .on_hover_text(
                        "timing.steps: half-steps to walk (1: the paper's half-step); at each \
                         heel strike the support changes to the landing foot",
                    );
                r.widget_info(|| {
                    let mut i = egui::WidgetInfo::drag_value(true, steps as f64);
                    i.label = Some("half-steps to walk".into());
                    i
                });
                *drag |= r.dragged();
                ui.end_row();
            });
            ui.checkbox(
                &mut sc.timing.end_at_touchdown,
                "end at the swing foot's touch-down",
            )
            .on_hover_text(
                "the half-step ends at heel strike; off: run to the duration (the swing foot \
                 has no contact and may go through the ground)",
            );
            ui.small("Body and timing edits rebuild the reference (slower).");
        });
}
