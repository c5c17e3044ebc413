//! The workbench's panels, drawn with egui from an [`App`]. No window or GPU here: the 3D view
//! arrives as an egui texture id (or none, in tests), and the window layer renders into it.

use super::{App, RunResult, SPEEDS};
use crate::fuzzy::Fis;
use crate::model::NJ;
use crate::scenario::{LocalKind, Schedule, ScheduledPid};
use crate::sim::{Controller, Recording};
use egui::{Color32, RichText, Ui};
use egui_plot::{Legend, Line, LineStyle, Plot, PlotPoints, Points, Polygon, VLine};

/// The central tabs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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
    fn label(self) -> &'static str {
        match self {
            Tab::View3d => "3D view",
            Tab::Plots => "Plots",
            Tab::Fuzzy => "Fuzzy editor",
        }
    }
}

/// What the window layer hands the UI for the 3D view and gets back.
#[derive(Default)]
pub struct View3d {
    /// The texture holding the last rendered picture and its size in px.
    pub texture: Option<(egui::TextureId, [u32; 2])>,
    /// The size the view wants, px (set by the UI).
    pub want_px: [u32; 2],
    /// The last frame's render time, ms (shown).
    pub render_ms: f64,
    /// The last frame's whole time, ms.
    pub frame_ms: f64,
}

/// Plot legends: small, see-through, in the order the lines were added (NB … PB).
fn legend() -> Legend {
    Legend::default()
        .text_style(egui::TextStyle::Small)
        .background_alpha(0.5)
        .follow_insertion_order(true)
}

const RED: Color32 = Color32::from_rgb(230, 80, 70);
const ORANGE: Color32 = Color32::from_rgb(240, 160, 40);

/// Draws the whole workbench into `ui` (the root ui of a pass).
pub fn workbench(ui: &mut Ui, app: &mut App, view: &mut View3d) {
    shortcuts(ui, app);
    egui::Panel::top("menu").show(ui, |ui| top_bar(ui, app));
    egui::Panel::bottom("time")
        .resizable(false)
        .show(ui, |ui| time_panel(ui, app));
    app.layout.left_px = side_panel(
        ui,
        egui::Panel::left("scenario"),
        app.layout.left_px,
        |ui| scenario_panel(ui, app),
    );
    app.layout.right_px = side_panel(
        ui,
        egui::Panel::right("metrics"),
        app.layout.right_px,
        |ui| metrics_panel(ui, app, view),
    );
    egui::CentralPanel::default().show(ui, |ui| {
        ui.horizontal(|ui| {
            for t in Tab::ALL {
                ui.selectable_value(&mut app.tab, t, t.label());
            }
        });
        ui.separator();
        match app.tab {
            Tab::View3d => view_3d(ui, app, view),
            Tab::Plots => plots(ui, app),
            Tab::Fuzzy => fuzzy_editor(ui, app),
        }
    });
    if app.confirm_quit {
        quit_dialog(ui, app);
    }
    if !ui.ctx().input(|i| i.pointer.any_down()) {
        app.end_gesture();
    }
}

/// A resizable side panel of the given width (the persisted layout) with its content scrolled
/// and filling the width; returns the width it has now (the user may have dragged its edge).
fn side_panel(ui: &mut Ui, panel: egui::Panel, width_px: f32, add: impl FnOnce(&mut Ui)) -> f32 {
    panel
        .resizable(true)
        .default_size(width_px)
        .show(ui, |ui| {
            egui::ScrollArea::vertical()
                .auto_shrink([false, true])
                .show(ui, add);
        })
        .response
        .rect
        .width()
}

fn shortcuts(ui: &mut Ui, app: &mut App) {
    let ctx = ui.ctx().clone();
    let typing = ctx.egui_wants_keyboard_input();
    let (undo, redo) = ctx.input_mut(|i| {
        let redo = i.consume_key(
            egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
            egui::Key::Z,
        );
        let undo = i.consume_key(egui::Modifiers::COMMAND, egui::Key::Z);
        (undo, redo)
    });
    if redo {
        app.redo();
    } else if undo {
        app.undo();
    }
    if typing {
        return;
    }
    let n = app.len();
    let (left, right, home, end, space) = ctx.input(|i| {
        (
            i.key_pressed(egui::Key::ArrowLeft),
            i.key_pressed(egui::Key::ArrowRight),
            i.key_pressed(egui::Key::Home),
            i.key_pressed(egui::Key::End),
            i.key_pressed(egui::Key::Space),
        )
    });
    if left {
        app.play.playing = false;
        app.set_cursor(app.cursor.saturating_sub(1));
    }
    if right {
        app.play.playing = false;
        app.set_cursor(app.cursor + 1);
    }
    if home {
        app.set_cursor(0);
    }
    if end {
        app.set_cursor(n.saturating_sub(1));
    }
    if space {
        toggle_play(app);
    }
}

fn toggle_play(app: &mut App) {
    if !app.play.playing && app.cursor + 1 >= app.len() {
        app.set_cursor(0);
    }
    app.play.playing = !app.play.playing;
    app.play.t = app.cursor as f64 * app.dt();
}

/// Whether a path is typed in the path field; else ask rfd (None when no dialog is available).
fn pick(app: &mut App, save: bool, what: &str, exts: &[&str]) -> Option<std::path::PathBuf> {
    let typed = app.typed_path.trim();
    if !typed.is_empty() {
        return Some(std::path::PathBuf::from(typed));
    }
    if cfg!(test) || std::env::var_os("HALFSTEP_NO_DIALOG").is_some() {
        app.status = "error: type a path in the path field".into();
        return None;
    }
    let d = rfd::FileDialog::new().add_filter(what, exts);
    let r = if save { d.save_file() } else { d.pick_file() };
    if r.is_none() {
        app.status = "no file chosen (no dialog available? type a path in the path field)".into();
    }
    r
}

fn top_bar(ui: &mut Ui, app: &mut App) {
    egui::MenuBar::new().ui(ui, |ui| {
        ui.menu_button("File", |ui| {
            if ui.button("Open scenario...").clicked()
                && let Some(p) = pick(app, false, "scenario", &["toml"])
            {
                app.open(&p);
            }
            if ui.button("Save").clicked() {
                match app.path.clone() {
                    Some(p) => {
                        app.save_to(&p);
                    }
                    None => {
                        if let Some(p) = pick(app, true, "scenario", &["toml"]) {
                            app.save_to(&p);
                        }
                    }
                }
            }
            if ui.button("Save as...").clicked()
                && let Some(p) = pick(app, true, "scenario", &["toml"])
            {
                app.save_to(&p);
            }
            ui.separator();
            if ui.button("Export CSV (every sample)...").clicked()
                && let Some(p) = pick(app, true, "CSV", &["csv"])
            {
                app.export_csv(&p, false);
            }
            if ui
                .button("Export CSV of the selected range...")
                .on_hover_text("the range is set in the time panel")
                .clicked()
                && let Some(p) = pick(app, true, "CSV", &["csv"])
            {
                app.export_csv(&p, true);
            }
            if ui.button("Import .fis/.fll...").clicked()
                && let Some(p) = pick(app, false, "fuzzy system", &["fis", "fll"])
            {
                app.import_fis(&p);
            }
            if ui.button("Export .fis/.fll...").clicked()
                && let Some(p) = pick(app, true, "fuzzy system", &["fis", "fll"])
            {
                app.export_fis(&p);
            }
            if ui.button("Screenshot of the 3D view...").clicked()
                && let Some(p) = pick(app, true, "PNG", &["png"])
            {
                app.screenshot_request = Some((app.shot_size.0, app.shot_size.1, p));
            }
            ui.separator();
            if ui.button("Quit").clicked() {
                app.request_quit();
            }
        });
        ui.menu_button("Edit", |ui| {
            if ui
                .add_enabled(app.can_undo(), egui::Button::new("Undo (Ctrl+Z)"))
                .clicked()
            {
                app.undo();
            }
            if ui
                .add_enabled(app.can_redo(), egui::Button::new("Redo (Ctrl+Shift+Z)"))
                .clicked()
            {
                app.redo();
            }
        });
        ui.label("path:");
        ui.add(
            egui::TextEdit::singleline(&mut app.typed_path)
                .hint_text("typed path for Open/Save/Export (else a dialog)")
                .desired_width(260.0),
        );
        let title = match &app.path {
            Some(p) => p.display().to_string(),
            None => format!("{} (built-in)", app.scenario.name),
        };
        ui.label(format!("{title}{}", if app.dirty { " *" } else { "" }));
    });
    if let Some(p) = app.recovery_found.clone() {
        ui.horizontal(|ui| {
            ui.colored_label(ORANGE, "Unsaved edits from a previous session were found.");
            if ui.button("Restore them").clicked() {
                if let Ok(sc) = crate::scenario::Scenario::load(&p)
                    && app.replace_scenario(sc, None)
                {
                    app.dirty = true;
                }
                app.recovery_found = None;
            }
            if ui.button("Discard").clicked() {
                app.clear_recovery();
                app.recovery_found = None;
            }
        });
    }
    let color = if app.status.starts_with("error") {
        RED
    } else {
        ui.visuals().text_color()
    };
    ui.colored_label(color, &app.status);
}

impl App {
    /// Asks to quit: at once when nothing is unsaved, else through the dialog.
    pub fn request_quit(&mut self) {
        if self.dirty {
            self.confirm_quit = true;
        } else {
            self.quit = true;
        }
    }
}

fn quit_dialog(ui: &mut Ui, app: &mut App) {
    egui::Window::new("Unsaved edits")
        .collapsible(false)
        .resizable(false)
        .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ui.ctx(), |ui| {
            ui.label("The scenario has unsaved edits (kept in the recovery file).");
            ui.horizontal(|ui| {
                if ui.button("Save and quit").clicked() {
                    let ok = match app.path.clone() {
                        Some(p) => app.save_to(&p),
                        None => pick(app, true, "scenario", &["toml"])
                            .map(|p| app.save_to(&p))
                            .unwrap_or(false),
                    };
                    if ok {
                        app.quit = true;
                    }
                    app.confirm_quit = false;
                }
                if ui.button("Quit without saving").clicked() {
                    app.clear_recovery();
                    app.quit = true;
                }
                if ui.button("Cancel").clicked() {
                    app.confirm_quit = false;
                }
            });
        });
}

fn time_panel(ui: &mut Ui, app: &mut App) {
    let n = app.len();
    let dt_ms = app.dt() * 1e3;
    ui.horizontal(|ui| {
        if ui.button("Run from start").clicked() {
            app.set_cursor(0);
            app.play.playing = true;
        }
        if ui
            .button("Run to cursor")
            .on_hover_text("play from the start, stop here")
            .clicked()
        {
            app.run_to_cursor();
        }
        if ui.button("Step").on_hover_text("one sample").clicked() {
            app.play.playing = false;
            app.set_cursor(app.cursor + 1);
        }
        let label = if app.play.playing { "Pause" } else { "Play" };
        if ui.button(label).clicked() {
            toggle_play(app);
        }
        egui::ComboBox::from_label("speed")
            .selected_text(speed_text(app.play.speed))
            .show_ui(ui, |ui| {
                for s in SPEEDS {
                    ui.selectable_value(&mut app.play.speed, s, speed_text(s));
                }
            });
        ui.checkbox(&mut app.play.looping, "loop");
        ui.separator();
        ui.label(
            RichText::new(format!(
                "t = {:.1} ms / {:.0} ms   (sample {} of {})",
                app.cursor_ms(),
                n.saturating_sub(1) as f64 * dt_ms,
                app.cursor,
                n.saturating_sub(1)
            ))
            .monospace(),
        );
    });
    if n == 0 {
        ui.colored_label(RED, "no recording");
        return;
    }
    let mut c = app.cursor;
    let w = ui.available_width();
    ui.spacing_mut().slider_width = (w - 60.0).max(50.0);
    let r = ui.add(
        egui::Slider::new(&mut c, 0..=n - 1)
            .show_value(false)
            .text("time"),
    );
    if r.changed() {
        app.play.playing = false;
        app.set_cursor(c);
    }
    // Markers under the scrubber.
    let (rect, resp) = ui.allocate_exact_size(
        egui::vec2(ui.spacing().slider_width, 14.0),
        egui::Sense::click(),
    );
    let x_of = |i: usize| rect.left() + rect.width() * i as f32 / (n - 1).max(1) as f32;
    let p = ui.painter_at(rect);
    p.rect_filled(rect, 2.0, ui.visuals().extreme_bg_color);
    let (ra, rb) = (app.range.0.min(n - 1), app.range.1.min(n - 1));
    if (ra.min(rb), ra.max(rb)) != (0, n - 1) {
        let sel = egui::Rect::from_x_y_ranges(
            x_of(ra.min(rb))..=x_of(ra.max(rb)).max(x_of(ra.min(rb)) + 1.0),
            rect.y_range(),
        );
        p.rect_filled(sel, 0.0, Color32::from_rgba_unmultiplied(70, 130, 220, 60));
    }
    if let Some(run) = &app.run {
        if let Some(i) = run.left_zone {
            p.vline(x_of(i), rect.y_range(), egui::Stroke::new(2.0, ORANGE));
            p.text(
                egui::pos2(x_of(i) + 3.0, rect.center().y),
                egui::Align2::LEFT_CENTER,
                "ZMP left the zone",
                egui::FontId::proportional(10.0),
                ORANGE,
            );
        }
        if let Some(i) = run.double_support.or(run.double_support_ref) {
            let green = Color32::from_rgb(90, 190, 90);
            p.vline(x_of(i), rect.y_range(), egui::Stroke::new(2.0, green));
            p.text(
                egui::pos2(x_of(i) - 3.0, rect.center().y),
                egui::Align2::RIGHT_CENTER,
                if run.double_support.is_some() {
                    "double support"
                } else {
                    "double support (planned)"
                },
                egui::FontId::proportional(10.0),
                green,
            );
        }
        if let Some(i) = run.lost {
            p.vline(x_of(i), rect.y_range(), egui::Stroke::new(2.0, RED));
            p.text(
                egui::pos2(x_of(i) - 3.0, rect.center().y),
                egui::Align2::RIGHT_CENTER,
                "balance lost",
                egui::FontId::proportional(10.0),
                RED,
            );
        }
    }
    p.vline(
        x_of(app.cursor),
        rect.y_range(),
        egui::Stroke::new(1.5, ui.visuals().strong_text_color()),
    );
    if resp.clicked()
        && let Some(pos) = resp.interact_pointer_pos()
    {
        let f = ((pos.x - rect.left()) / rect.width()).clamp(0.0, 1.0);
        app.set_cursor((f * (n - 1) as f32).round() as usize);
    }
    range_row(ui, app);
}

/// The selected time range (for the CSV export of a range), in ms, settable from the cursor.
fn range_row(ui: &mut Ui, app: &mut App) {
    let n = app.len();
    let dt_ms = app.dt() * 1e3;
    let last = n.saturating_sub(1);
    ui.horizontal(|ui| {
        ui.label("selected range");
        let (mut a, mut b) = (app.range.0.min(last), app.range.1.min(last));
        let mut a_ms = a as f64 * dt_ms;
        let mut b_ms = b as f64 * dt_ms;
        let max_ms = last as f64 * dt_ms;
        let (ca, _) = num(ui, "range from", &mut a_ms, 0.0..=max_ms, dt_ms, " ms");
        ui.label("to");
        let (cb, _) = num(ui, "range to", &mut b_ms, 0.0..=max_ms, dt_ms, " ms");
        if ca {
            a = (a_ms / dt_ms).round() as usize;
        }
        if cb {
            b = (b_ms / dt_ms).round() as usize;
        }
        if ui.small_button("from cursor").clicked() {
            a = app.cursor;
        }
        if ui.small_button("to cursor").clicked() {
            b = app.cursor;
        }
        if ui.small_button("all").clicked() {
            (a, b) = (0, last);
        }
        app.range = (a.min(last), b.min(last));
        ui.label(format!("({} samples)", a.abs_diff(b) + 1));
    });
}

fn speed_text(s: f64) -> String {
    if s >= 1.0 {
        format!("{s}x")
    } else {
        format!("1/{}x", (1.0 / s).round())
    }
}

/// A numeric field with a unit, clamped to `range`. Returns (changed, dragging).
fn num(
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

fn scenario_panel(ui: &mut Ui, app: &mut App) {
    let before = app.scenario.clone();
    let mut drag = false;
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
    egui::CollapsingHeader::new("Perturbation")
        .default_open(true)
        .show(ui, |ui| {
            egui::Grid::new("pert").show(ui, |ui| {
                let keys: Vec<String> = sc.perturbation.offsets_deg.keys().cloned().collect();
                for k in keys {
                    ui.label(format!("joint {k}"));
                    if let Some(v) = sc.perturbation.offsets_deg.get_mut(&k) {
                        drag |= num(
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
                ui.add(egui::DragValue::new(&mut j).range(1..=NJ).prefix("joint "));
                ui.data_mut(|d| d.insert_temp(id, j));
                if ui.button("add offset").clicked() {
                    sc.perturbation
                        .offsets_deg
                        .entry(j.to_string())
                        .or_insert(1.0);
                }
            });
        });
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
    egui::CollapsingHeader::new("Fuzzy: k_fuzzy schedule and scales")
        .default_open(false)
        .show(ui, |ui| {
            let f = &mut sc.control.fuzzy;
            schedule_rows(
                ui,
                "kf",
                std::slice::from_mut(&mut f.k_fuzzy),
                "",
                &mut drag,
            );
            egui::Grid::new("scales").show(ui, |ui| {
                ui.label("error scale");
                drag |= num(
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
                drag |= num(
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
                drag |= num(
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
    egui::CollapsingHeader::new("Body and timing")
        .default_open(false)
        .show(ui, |ui| {
            egui::Grid::new("body").show(ui, |ui| {
                ui.label("mass");
                drag |= num(ui, "mass", &mut sc.body.mass_kg, 20.0..=200.0, 0.5, " kg").1;
                ui.end_row();
                ui.label("height");
                drag |= num(ui, "height", &mut sc.body.height_m, 1.0..=2.3, 0.01, " m").1;
                ui.end_row();
                ui.label("duration");
                drag |= num(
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
                drag |= num(ui, "sample time", &mut ms, 1.0..=100.0, 0.1, " ms").1;
                sc.timing.sample_s = ms * 1e-3;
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
    if app.scenario != before {
        app.apply_edit(before, drag);
    }
}

/// One column of the metrics panel: its rows ([`metric_rows`]) or the error that stopped the run.
type Column = Result<Vec<(&'static str, String)>, String>;

/// The metrics panel's rows: label with unit, and the value of `m` as text ("-" when not
/// finite or absent).
fn metric_rows(m: &crate::metrics::Metrics) -> Vec<(&'static str, String)> {
    let ms = |t: Option<f64>| t.map_or(f64::NAN, |t| t * 1e3);
    vec![
        ("ZMP dev. max [mm]", fmt(m.zmp_dev_max_mm)),
        ("ZMP dev. RMS [mm]", fmt(m.zmp_dev_rms_mm)),
        ("outside zone [ms]", fmt(m.time_outside_zone_s * 1e3)),
        ("ZMP margin min [mm]", fmt(m.zmp_margin_min_mm)),
        ("ZMP ringing [mm]", fmt(m.zmp_ringing_mm)),
        ("ZMP step lag-1 [-]", fmt(m.zmp_step_lag1)),
        ("ξ dev. max [mm]", fmt(m.capture_point_dev_max_mm)),
        ("ξ margin min [mm]", fmt(m.capture_point_margin_min_mm)),
        (
            "ξ left region at [ms]",
            m.capture_point_left_region_s
                .map_or("never".into(), |t| fmt(t * 1e3)),
        ),
        ("final joint err. [deg]", fmt(m.final_joint_error_deg)),
        (
            "final perturbed err. [deg]",
            fmt(m.final_perturbed_joint_error_deg),
        ),
        (
            "perturbed err. start to end [deg]",
            format!(
                "{} to {}",
                fmt(m.perturbed_error_initial_deg),
                fmt(m.perturbed_error_final_deg)
            ),
        ),
        (
            "perturbed err. diminishing",
            if m.perturbed_error_diminishing {
                "yes"
            } else {
                "no"
            }
            .into(),
        ),
        ("final pelvis err. [mm]", fmt(m.final_pelvis_error_mm)),
        ("effort [-]", fmt(m.effort)),
        ("ZMP vel. RMS [mm/s]", fmt(m.zmp_velocity_rms_mm_s)),
        ("swing touch-down [ms]", fmt(ms(m.swing_touchdown_s))),
        ("swing foot lowest [mm]", fmt(m.swing_sole_min_mm)),
    ]
}

fn fmt(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2}")
    } else {
        "-".into()
    }
}

fn metrics_panel(ui: &mut Ui, app: &mut App, view: &View3d) {
    ui.heading("Outcome");
    if let Some(r) = &app.run {
        let c = if r.lost.is_some() || r.error.is_some() {
            RED
        } else {
            Color32::from_rgb(90, 190, 90)
        };
        ui.colored_label(c, format!("{:?}: {}", r.kind, r.outcome()));
    }
    ui.label(format!(
        "re-simulation: {:.0} ms (both regulators)",
        app.last_sim_ms
    ));
    ui.label(format!(
        "frame: {:.1} ms, 3D: {:.1} ms",
        view.frame_ms, view.render_ms
    ));
    ui.separator();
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
        (Controller::Baseline.name(), rows_extra[0].clone()),
        (Controller::ZmpOnly.name(), rows_extra[1].clone()),
        (Controller::Pid.name(), rows_p.map(Ok)),
        (Controller::Fuzzy.name(), rows_f.map(Ok)),
    ];
    let labels: Vec<&str> = cols
        .iter()
        .find_map(|c| match &c.1 {
            Some(Ok(r)) => Some(r.iter().map(|row| row.0).collect()),
            _ => None,
        })
        .unwrap_or_default();
    egui::ScrollArea::horizontal()
        .id_salt("metrics scroll")
        .auto_shrink([false, true])
        .max_width(ui.available_width())
        .show(ui, |ui| {
            egui::Grid::new("metrics").striped(true).show(ui, |ui| {
                ui.label("");
                for (name, _) in &cols {
                    ui.label(RichText::new(*name).strong());
                }
                ui.end_row();
                for (k, label) in labels.iter().enumerate() {
                    ui.label(*label);
                    for (_, c) in &cols {
                        ui.label(match c {
                            Some(Ok(r)) => r.get(k).map_or("-".into(), |v| v.1.clone()),
                            Some(Err(_)) => "error".into(),
                            None => "...".into(),
                        });
                    }
                    ui.end_row();
                }
                ui.label("outcome");
                for text in &outcomes {
                    ui.label(text);
                }
                ui.end_row();
            });
        });
    ui.small("baseline: u_ref only; zmp_only: u_ref + Δu_ZMP; pid, fuzzy: + the local regulator");
    ui.separator();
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
        ui.small(format!("ghost: {:?}, {}", g.kind, g.outcome()));
    }
    ui.separator();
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

fn view_3d(ui: &mut Ui, app: &mut App, view: &mut View3d) {
    ui.horizontal(|ui| {
        for v in [
            crate::scene::View::Perspective,
            crate::scene::View::Sagittal,
            crate::scene::View::Frontal,
            crate::scene::View::Top,
        ] {
            if ui.button(v.name()).clicked() {
                app.camera = crate::scene::Camera::preset(v);
                app.scene_dirty = true;
            }
        }
        ui.small("drag: orbit · right/middle drag: pan · scroll: zoom");
    });
    let size = ui.available_size();
    let ppp = ui.ctx().pixels_per_point();
    let want = [
        ((size.x * ppp) as u32).clamp(16, 4096),
        ((size.y * ppp) as u32).clamp(16, 4096),
    ];
    if want != view.want_px {
        view.want_px = want;
        app.scene_dirty = true;
    }
    let (rect, resp) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
    match view.texture {
        Some((id, _)) => {
            ui.painter().image(
                id,
                rect,
                egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                Color32::WHITE,
            );
        }
        None => {
            ui.painter()
                .rect_filled(rect, 0.0, ui.visuals().extreme_bg_color);
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "3D view (no renderer)",
                egui::FontId::proportional(14.0),
                ui.visuals().weak_text_color(),
            );
        }
    }
    let d = resp.drag_delta();
    if d != egui::Vec2::ZERO {
        if resp.dragged_by(egui::PointerButton::Primary) {
            app.camera
                .orbit(-f64::from(d.x) * 0.01, f64::from(d.y) * 0.01);
        } else {
            app.camera
                .pan(f64::from(d.x), f64::from(d.y), f64::from(rect.height()));
        }
        app.scene_dirty = true;
    }
    if resp.hovered() {
        let s = ui.ctx().input(|i| i.smooth_scroll_delta.y);
        if s != 0.0 {
            app.camera.zoom((-f64::from(s) * 0.002).exp());
            app.scene_dirty = true;
        }
    }
    if let Some(r) = &app.run
        && r.lost.is_some_and(|l| app.cursor >= l)
    {
        ui.painter().text(
            rect.left_top() + egui::vec2(8.0, 8.0),
            egui::Align2::LEFT_TOP,
            r.outcome(),
            egui::FontId::proportional(16.0),
            RED,
        );
    }
}

fn finite(v: f64) -> f64 {
    if v.is_finite() { v } else { f64::NAN }
}

/// The visible range of a plot and its size, px: what a line needs to be drawn.
#[derive(Clone, Copy, Debug)]
struct Win {
    x0_ms: f64,
    x1_ms: f64,
    px: usize,
    /// Visible y span (plot units) and the frame's height, px (0 when unknown).
    y_span: f64,
    py: f64,
}

impl Win {
    fn of(p: &egui_plot::PlotUi) -> Win {
        let t = p.transform();
        let (b, w, h) = (t.bounds(), t.frame().width(), t.frame().height());
        let (x0, x1) = (b.min()[0], b.max()[0]);
        let y_span = b.max()[1] - b.min()[1];
        let (y_span, py) = if y_span.is_finite() && y_span > 0.0 && h.is_finite() && h >= 1.0 {
            (y_span, f64::from(h))
        } else {
            (0.0, 0.0)
        };
        if x0.is_finite() && x1.is_finite() && x1 > x0 && w.is_finite() && w >= 1.0 {
            Win {
                x0_ms: x0,
                x1_ms: x1,
                px: w as usize,
                y_span,
                py,
            }
        } else {
            Win {
                x0_ms: f64::NEG_INFINITY,
                x1_ms: f64::INFINITY,
                px: 1024,
                y_span,
                py,
            }
        }
    }
}

/// Simplifies a polyline of increasing x to the fewest kept points such that every dropped
/// point lies within `tol_px` (vertically, with `sx`, `sy` px per unit) of the segment between
/// the kept points around it: the sleeve method, one pass. A flat or straight stretch becomes
/// one segment. First and last points stay; points with a non-increasing x are kept.
fn simplify(pts: &mut Vec<[f64; 2]>, sx: f64, sy: f64, tol_px: f64) {
    let n = pts.len();
    if n < 3 || !(sx > 0.0 && sy > 0.0 && sx.is_finite() && sy.is_finite()) {
        return;
    }
    let mut out = 1; // pts[..out] are kept; pts[out - 1] is the anchor
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    let mut i = 1;
    while i < n {
        let (a, p) = (pts[out - 1], pts[i]);
        let dx = (p[0] - a[0]) * sx;
        let dy = (p[1] - a[1]) * sy;
        if dx <= 0.0 {
            pts[out] = p;
            out += 1;
            (lo, hi) = (f64::NEG_INFINITY, f64::INFINITY);
            i += 1;
            continue;
        }
        let slope = dy / dx;
        if (slope < lo || slope > hi) && i > 1 && pts[i - 1] != a {
            // The chord to p would leave some earlier point behind: keep the previous point
            // and start again from it (p is looked at again from there).
            pts[out] = pts[i - 1];
            out += 1;
            (lo, hi) = (f64::NEG_INFINITY, f64::INFINITY);
            continue;
        }
        lo = lo.max((dy - tol_px) / dx);
        hi = hi.min((dy + tol_px) / dx);
        i += 1;
    }
    if pts[out - 1] != pts[n - 1] {
        pts[out] = pts[n - 1];
        out += 1;
    }
    pts.truncate(out);
}

/// A time series of `rec`, decimated to the minimum and maximum of each pixel column when
/// there are more than two samples per pixel (the drawn curve is the same; a software
/// rasteriser pays for every segment). The whole recording is always given, so the plot's
/// automatic bounds see all of it; the columns are those of the visible range `w` (zoomed in,
/// more of them). Non-finite values are left out.
fn series(rec: &Recording, w: Win, f: impl Fn(usize) -> f64) -> PlotPoints<'static> {
    let n = rec.len();
    let (i0, i1, m) = (0, n, n);
    let full_ms = match (rec.t.first(), rec.t.last()) {
        (Some(a), Some(b)) => (b - a) * 1e3,
        _ => 0.0,
    };
    let vis_ms = w.x1_ms - w.x0_ms;
    let zoom = if vis_ms.is_finite() && vis_ms > 0.0 {
        (full_ms / vis_ms).max(1.0)
    } else {
        1.0
    };
    let cols = ((w.px.max(1) as f64 * zoom).min(n as f64) as usize).max(1);
    let mut pts = Vec::with_capacity(m.min(2 * cols + 2));
    if m <= 2 * cols {
        pts.extend((i0..i1).filter_map(|i| {
            let y = f(i);
            y.is_finite().then_some([rec.t[i] * 1e3, y])
        }));
    } else {
        for c in 0..cols {
            let (lo, hi) = (i0 + c * m / cols, i0 + (c + 1) * m / cols);
            let (mut imin, mut imax) = (None::<(usize, f64)>, None::<(usize, f64)>);
            for i in lo..hi {
                let y = f(i);
                if !y.is_finite() {
                    continue;
                }
                if imin.is_none_or(|(_, v)| y < v) {
                    imin = Some((i, y));
                }
                if imax.is_none_or(|(_, v)| y > v) {
                    imax = Some((i, y));
                }
            }
            let (Some(a), Some(b)) = (imin, imax) else {
                continue;
            };
            let (a, b) = if a.0 <= b.0 { (a, b) } else { (b, a) };
            pts.push([rec.t[a.0] * 1e3, a.1]);
            if b.0 != a.0 {
                pts.push([rec.t[b.0] * 1e3, b.1]);
            }
        }
    }
    // Simplified to half a pixel. The y scale is the larger of the visible one and the data's
    // own (the automatic bounds hold all the data, so this never coarsens the curve).
    let (lo, hi) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
            (a.min(q[1]), b.max(q[1]))
        });
    let py = if w.py > 0.0 { w.py } else { 100.0 };
    let sy_data = if hi > lo { py / (hi - lo) } else { 0.0 };
    let sy_vis = if w.y_span > 0.0 { py / w.y_span } else { 0.0 };
    let sx = w.px.max(1) as f64 * zoom / full_ms.max(1e-9);
    let sy = sy_data.max(sy_vis);
    if hi > lo {
        simplify(&mut pts, sx, sy, 0.5);
    } else if pts.len() > 2 {
        // A constant: two points.
        let last = pts[pts.len() - 1];
        pts.truncate(1);
        pts.push(last);
    }
    pts.into()
}

fn plots(ui: &mut Ui, app: &mut App) {
    let Some(run) = &app.run else {
        ui.label("no recording");
        return;
    };
    let rec = &run.rec;
    let ghost = app.show_ghost.then_some(app.ghost.as_ref()).flatten();
    let cursor_ms = app.cursor_ms();
    let zone = app.scenario.control.zone_mm;
    let link = ui.make_persistent_id("plotlink");
    let h = ((ui.available_height() - 40.0) / 3.0).max(110.0);
    let mut clicked: Option<f64> = None;
    let half = (ui.available_width() / 2.0 - 12.0).max(120.0);
    let mut plot = |ui: &mut Ui, id: &str, build: &dyn Fn(&mut egui_plot::PlotUi, Win)| {
        let r = Plot::new(id)
            .height(h)
            .width(half)
            .x_axis_label("t [ms]")
            .y_axis_label(id)
            .legend(legend())
            .link_axis(link, [true, false])
            .link_cursor(link, [true, false])
            .allow_scroll(false)
            .show(ui, |p| {
                let w = Win::of(p);
                build(p, w);
                p.vline(VLine::new("cursor", cursor_ms).color(Color32::GRAY));
                p.pointer_coordinate()
            });
        if r.response.clicked()
            && let Some(c) = r.inner
        {
            clicked = Some(c.x);
        }
    };
    egui::ScrollArea::vertical().show(ui, |ui| {
        ui.horizontal(|ui| {
            for (axis, name) in [(0usize, "ZMP x [mm]"), (1, "ZMP y [mm]")] {
                plot(ui, name, &|p, w| {
                    p.line(Line::new(
                        "reference",
                        series(rec, w, |i| rec.zmp_ref[i][axis] * 1e3),
                    ));
                    p.line(
                        Line::new(
                            "zone +",
                            series(rec, w, |i| rec.zmp_ref[i][axis] * 1e3 + zone),
                        )
                        .color(Color32::DARK_GRAY),
                    );
                    p.line(
                        Line::new(
                            "zone -",
                            series(rec, w, |i| rec.zmp_ref[i][axis] * 1e3 - zone),
                        )
                        .color(Color32::DARK_GRAY),
                    );
                    p.line(Line::new(
                        name.to_string(),
                        series(rec, w, |i| finite(rec.zmp[i][axis] * 1e3)),
                    ));
                    p.line(
                        Line::new("sensed", series(rec, w, |i| sensed_mm(rec, i, axis)))
                            .style(LineStyle::dashed_dense()),
                    );
                    if let Some(g) = ghost {
                        p.line(
                            Line::new(
                                "previous run",
                                series(&g.rec, w, |i| g.rec.zmp[i][axis] * 1e3),
                            )
                            .style(LineStyle::dotted_loose()),
                        );
                    }
                });
            }
        });
        ui.horizontal(|ui| {
            for (axis, name) in [
                (0usize, "ZMP and capture point x [mm]"),
                (1, "ZMP and capture point y [mm]"),
            ] {
                plot(ui, name, &|p, w| zmp_and_capture_point(p, w, rec, axis));
            }
        });
        ui.horizontal(|ui| {
            plot(ui, "joint errors [deg]", &|p, w| {
                for &j in &app.scenario.control.local_joints {
                    if j == 0 || j > NJ {
                        continue;
                    }
                    p.line(Line::new(
                        format!("joint {j}"),
                        series(rec, w, |i| {
                            (Recording::row(&rec.q_ref, i)[j - 1]
                                - Recording::row(&rec.q, i)[j - 1])
                                .to_degrees()
                        }),
                    ));
                }
            });
            plot(ui, "Δu_ZMP and Δu_local (sum over joints)", &|p, w| {
                p.line(Line::new(
                    "Δu_ZMP",
                    series(rec, w, |i| Recording::row(&rec.du_zmp, i).iter().sum()),
                ));
                p.line(Line::new(
                    "Δu_local",
                    series(rec, w, |i| Recording::row(&rec.du_local, i).iter().sum()),
                ));
            });
        });
        ui.horizontal(|ui| {
            plot(ui, "gains and k_fuzzy", &|p, w| {
                let g = rec.gain_names.len();
                for (k, name) in rec.gain_names.iter().enumerate() {
                    if name.starts_with("kd") || name.starts_with("ki") {
                        continue;
                    }
                    p.line(Line::new(
                        name.clone(),
                        series(rec, w, |i| {
                            rec.gains.get(i * g + k).copied().unwrap_or(f64::NAN)
                        }),
                    ));
                }
            });
            // ZMP path under the feet (x/y), with the sole outline at the cursor.
            let r = Plot::new("zmp path")
                .height(h)
                .width(ui.available_width() - 8.0)
                .data_aspect(1.0)
                .legend(legend())
                .show(ui, |p| {
                    if let Some(poly) = rec.support.get(app.cursor) {
                        let pts: Vec<[f64; 2]> = poly
                            .points()
                            .iter()
                            .map(|q| [q[0] * 1e3, q[1] * 1e3])
                            .collect();
                        p.polygon(Polygon::new("support", pts));
                    }
                    let path = |f: &dyn Fn(usize) -> [f64; 2]| -> PlotPoints<'static> {
                        (0..rec.len())
                            .map(f)
                            .filter(|q| q[0].is_finite() && q[1].is_finite())
                            .map(|q| [q[0] * 1e3, q[1] * 1e3])
                            .collect::<Vec<_>>()
                            .into()
                    };
                    p.line(Line::new("ZMP ref path [mm]", path(&|i| rec.zmp_ref[i])));
                    p.line(Line::new("ZMP path [mm]", path(&|i| rec.zmp[i])));
                    if let Some(z) = rec.zmp.get(app.cursor) {
                        p.points(Points::new("now", vec![[z[0] * 1e3, z[1] * 1e3]]).radius(4.0));
                    }
                });
            let _ = r;
        });
        ui.horizontal(|ui| {
            plot(ui, "ZMP margin to the sole edge [mm]", &|p, w| {
                p.line(Line::new("margin", series(rec, w, |i| margin_mm(rec, i))));
                p.hline(egui_plot::HLine::new("edge", 0.0).color(RED));
            });
        });
    });
    if let Some(x) = clicked {
        let i = (x / (app.dt() * 1e3)).round().max(0.0) as usize;
        app.set_cursor(i);
    }
}

/// The sensed ZMP (what the regulators read) at sample `i` along `axis` (0 x, 1 y), mm; NaN
/// when the recording has none.
fn sensed_mm(rec: &Recording, i: usize, axis: usize) -> f64 {
    rec.zmp_sensed
        .get(i)
        .map_or(f64::NAN, |z| finite(z[axis] * 1e3))
}

/// One axis (0 x, 1 y) of the capture point ξ (actual and reference) with the ZMP (true,
/// sensed, reference), mm over ms: ξ should lead the ZMP and stay in the reachable region.
fn zmp_and_capture_point(p: &mut egui_plot::PlotUi, w: Win, rec: &Recording, axis: usize) {
    let at = |v: &Vec<[f64; 2]>, i: usize| v.get(i).map_or(f64::NAN, |z| finite(z[axis] * 1e3));
    p.line(Line::new("ZMP ref", series(rec, w, |i| at(&rec.zmp_ref, i))).color(ZMP_REF));
    p.line(Line::new("ZMP true", series(rec, w, |i| at(&rec.zmp, i))).color(ZMP_TRUE));
    p.line(
        Line::new("ZMP sensed", series(rec, w, |i| sensed_mm(rec, i, axis)))
            .color(ZMP_TRUE.gamma_multiply(0.6))
            .style(LineStyle::dashed_dense()),
    );
    p.line(Line::new("ξ ref", series(rec, w, |i| at(&rec.capture_point_ref, i))).color(XI_REF));
    p.line(
        Line::new(
            "ξ capture point",
            series(rec, w, |i| at(&rec.capture_point, i)),
        )
        .color(XI),
    );
}

/// Plot colours matching the 3D view's palette: ZMP reference blue, ZMP orange, capture point
/// purple, its reference light purple.
const ZMP_REF: Color32 = Color32::from_rgb(13, 89, 217);
const ZMP_TRUE: Color32 = Color32::from_rgb(242, 115, 0);
const XI: Color32 = Color32::from_rgb(128, 0, 158);
const XI_REF: Color32 = Color32::from_rgb(189, 153, 235);

/// Signed distance of the ZMP to the support polygon's edge, mm (negative outside).
fn margin_mm(rec: &Recording, i: usize) -> f64 {
    let p = rec.zmp[i];
    let pts = rec.support[i].points();
    let n = pts.len();
    if n < 3 || !p[0].is_finite() {
        return f64::NAN;
    }
    let mut d = f64::INFINITY;
    let mut inside = true;
    // Winding-agnostic: inside when all cross products share a sign.
    let mut sign = 0.0;
    for k in 0..n {
        let a = pts[k];
        let b = pts[(k + 1) % n];
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let cr = ex * (p[1] - a[1]) - ey * (p[0] - a[0]);
        if sign == 0.0 {
            sign = cr.signum();
        } else if cr.signum() != sign && cr != 0.0 {
            inside = false;
        }
        let l2 = ex * ex + ey * ey;
        let t = if l2 > 0.0 {
            (((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        d = d.min((a[0] + t * ex - p[0]).hypot(a[1] + t * ey - p[1]));
    }
    if inside { d * 1e3 } else { -d * 1e3 }
}

/// The fuzzy inputs at sample `i` for local joint `j` (paper number): scaled error and change.
fn fuzzy_inputs(app: &App, rec: &Recording, i: usize, j: usize) -> [f64; 2] {
    let f = &app.scenario.control.fuzzy;
    let e = |i: usize| Recording::row(&rec.q_ref, i)[j - 1] - Recording::row(&rec.q, i)[j - 1];
    let de = if i > 0 { e(i) - e(i - 1) } else { 0.0 };
    [f.error_scale * e(i), f.error_change_scale * de]
}

fn fuzzy_editor(ui: &mut Ui, app: &mut App) {
    let fis = match app.fis() {
        Ok(f) => f,
        Err(e) => {
            ui.colored_label(RED, format!("fuzzy system: {e}"));
            return;
        }
    };
    let mut edited = fis.clone();
    let mut drag = false;
    let mut note: Option<String> = None;
    let nvars = fis.inputs.len() + fis.outputs.len();
    if app.fuzzy_var >= nvars {
        app.fuzzy_var = 0;
    }
    ui.horizontal(|ui| {
        for k in 0..nvars {
            let v = var(&fis, k);
            let kind = if k < fis.inputs.len() {
                "input"
            } else {
                "output"
            };
            ui.selectable_value(&mut app.fuzzy_var, k, format!("{kind}: {}", v.name));
        }
    });
    // Firing at the cursor in the fuzzy run, for every regulated joint; the rule grid shows
    // the chosen one's.
    let fz_run = [app.run.as_ref(), app.other.as_ref()]
        .into_iter()
        .flatten()
        .find(|r| r.kind == LocalKind::Fuzzy && !r.rec.is_empty());
    let joints: Vec<usize> = (app.scenario.control.local_joints.iter().copied())
        .filter(|j| (1..=NJ).contains(j))
        .collect();
    if app.fuzzy_joint >= joints.len() {
        app.fuzzy_joint = 0;
    }
    let mut firing: Vec<Firing> = Vec::new();
    if let (Some(r), Ok(mut ev)) = (fz_run, fis.compile())
        && fis.inputs.len() == 2
    {
        let i = app.cursor.min(r.rec.len() - 1);
        for &j in &joints {
            let x = fuzzy_inputs(app, &r.rec, i, j);
            let out = ev.eval1(&x).unwrap_or(f64::NAN);
            firing.push(Firing {
                joint: j,
                x,
                out,
                strengths: ev.rule_strengths().to_vec(),
            });
        }
    }
    let sel = firing.get(app.fuzzy_joint);
    let inputs = sel.map(|f| (f.x, f.out, f.joint));
    let strengths = sel.map(|f| f.strengths.clone()).unwrap_or_default();
    let narrow = ui.available_width() < 820.0;
    if narrow {
        // Side by side the rule grid would be cut off: one column, scrolled.
        egui::ScrollArea::vertical()
            .id_salt("fuzzy editor")
            .show(ui, |ui| {
                mf_column(ui, app, &fis, &mut edited, &mut drag, &mut note, inputs);
                ui.separator();
                rules_column(ui, &fis, &mut edited, &strengths, inputs);
                ui.separator();
                firing_table(ui, &fis, &firing, &mut app.fuzzy_joint);
            });
    } else {
        ui.columns(2, |cols| {
            mf_column(
                &mut cols[0],
                app,
                &fis,
                &mut edited,
                &mut drag,
                &mut note,
                inputs,
            );
            rules_column(&mut cols[1], &fis, &mut edited, &strengths, inputs);
        });
    }
    if edited != fis
        && app.set_fis(&edited, drag)
        && let Some(n) = note
    {
        app.status = format!("{n}; {}", app.status);
    }
}

/// The fuzzy inputs at the cursor, the output and the joint they are for.
type AtCursor = Option<([f64; 2], f64, usize)>;

/// What the fuzzy regulator of one joint sees and does at the cursor.
struct Firing {
    /// Paper joint number.
    joint: usize,
    /// Scaled error and error change.
    x: [f64; 2],
    /// Defuzzified output (before k_fuzzy).
    out: f64,
    /// Firing strength of every rule.
    strengths: Vec<f64>,
}

/// Every regulated joint at the cursor: inputs, output and the strongest rule; choosing a row
/// shows its firing in the rule grid.
fn firing_table(ui: &mut Ui, fis: &Fis, firing: &[Firing], chosen: &mut usize) {
    ui.label(RichText::new("Firing at the cursor (fuzzy run), per regulated joint").strong());
    if firing.is_empty() {
        ui.label("no fuzzy run to show");
        return;
    }
    let set = |v: &crate::fuzzy::Variable, k: i32| {
        let name = v
            .mfs
            .get(k.unsigned_abs() as usize - 1)
            .map_or("?", |m| m.name.as_str());
        if k < 0 {
            format!("not {name}")
        } else {
            name.to_string()
        }
    };
    egui::Grid::new("firing").striped(true).show(ui, |ui| {
        for h in ["joint", "e", "Δe", "out", "strongest rule"] {
            ui.label(RichText::new(h).strong());
        }
        ui.end_row();
        for (k, f) in firing.iter().enumerate() {
            let sel = *chosen == k;
            let r = ui.radio_value(chosen, k, format!("{}", f.joint));
            r.widget_info(|| {
                egui::WidgetInfo::selected(
                    egui::Role::RadioButton,
                    true,
                    sel,
                    format!("firing joint {}", f.joint),
                )
            });
            ui.label(format!("{:.3}", f.x[0]));
            ui.label(format!("{:.3}", f.x[1]));
            ui.label(fmt(f.out));
            let best = f
                .strengths
                .iter()
                .enumerate()
                .filter(|(_, s)| **s > 0.0)
                .max_by(|a, b| a.1.total_cmp(b.1));
            match best.and_then(|(r, s)| fis.rules.get(r).map(|r| (r, s))) {
                Some((r, s)) => {
                    let ante: Vec<String> = r
                        .antecedent
                        .iter()
                        .zip(&fis.inputs)
                        .filter(|(a, _)| **a != 0)
                        .map(|(a, v)| set(v, *a))
                        .collect();
                    let cons = match (r.consequent.first(), fis.outputs.first()) {
                        (Some(&c), Some(v)) if c != 0 => set(v, c),
                        _ => "-".into(),
                    };
                    ui.label(format!("{} -> {cons}  ({s:.2})", ante.join(" & ")));
                }
                None => {
                    ui.label("none fires");
                }
            }
            ui.end_row();
        }
    });
}

/// The membership functions of the chosen variable: the draggable plot, the parameter grid,
/// add/remove.
fn mf_column(
    ui: &mut Ui,
    app: &App,
    fis: &Fis,
    edited: &mut Fis,
    drag: &mut bool,
    note: &mut Option<String>,
    inputs: AtCursor,
) {
    let k = app.fuzzy_var;
    let v = var(fis, k);
    let drag_id = ui.make_persistent_id("mf drag");
    let r = Plot::new("mfs")
        .height(220.0)
        .legend(legend())
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .show(ui, |p| {
            let n = 201;
            for mf in &v.mfs {
                let pts: Vec<[f64; 2]> = (0..n)
                    .map(|s| {
                        let x = v.range[0] + (v.range[1] - v.range[0]) * s as f64 / (n - 1) as f64;
                        [x, mf.eval(x)]
                    })
                    .collect();
                p.line(Line::new(mf.name.clone(), pts));
            }
            if let Some((x, out, _)) = inputs {
                let xv = if k < 2 { x[k] } else { out };
                if xv.is_finite() {
                    p.vline(VLine::new("at cursor", xv).color(Color32::GRAY));
                }
            }
            (p.pointer_coordinate(), p.pointer_coordinate_drag_delta().x)
        });
    r.response.widget_info(|| {
        egui::WidgetInfo::labeled(egui::Role::Canvas, true, "membership functions plot")
    });
    // Dragging a curve: the set under the pointer moves (primary button) or widens and
    // narrows about its centre (Shift or the secondary button).
    let (at, dx) = r.inner;
    let resp = &r.response;
    if resp.drag_started()
        && let Some(at) = at
    {
        let pick = v
            .mfs
            .iter()
            .enumerate()
            .filter(|(_, m)| m.centre().is_some())
            .min_by(|a, b| {
                let d = |m: &crate::fuzzy::Mf| (m.eval(at.x) - at.y).abs();
                d(a.1).total_cmp(&d(b.1))
            })
            .map(|(i, _)| i);
        let widen =
            resp.dragged_by(egui::PointerButton::Secondary) || ui.input(|i| i.modifiers.shift);
        if let Some(i) = pick {
            ui.data_mut(|d| d.insert_temp(drag_id, (k, i, widen)));
        }
    }
    let held: Option<(usize, usize, bool)> = ui.data(|d| d.get_temp(drag_id));
    if let Some((hk, i, widen)) = held {
        let span = (v.range[1] - v.range[0]).abs().max(1e-12);
        if hk == k
            && resp.dragged()
            && dx != 0.0
            && let Some(m) = var_mut(edited, k).mfs.get_mut(i)
        {
            if widen {
                m.scale_width((4.0 * f64::from(dx) / span).exp());
            } else {
                m.shift(f64::from(dx));
            }
            *drag = true;
        }
        if !resp.dragged() {
            ui.data_mut(|d| d.remove::<(usize, usize, bool)>(drag_id));
        }
    }
    ui.small("drag a curve: move it · Shift+drag or right-drag: widen/narrow");
    ui.label(RichText::new("Membership functions (drag or type the parameters)").strong());
    let vm = var_mut(edited, k);
    let mut remove: Option<usize> = None;
    let n_sets = vm.mfs.len();
    egui::Grid::new("mfparams").striped(true).show(ui, |ui| {
        for (mi, mf) in vm.mfs.iter_mut().enumerate() {
            let x = ui
                .add_enabled(n_sets > 1, egui::Button::new("x").small())
                .on_hover_text("remove this set (and the rules that use it)");
            x.widget_info(|| {
                egui::WidgetInfo::labeled(
                    egui::Role::Button,
                    n_sets > 1,
                    format!("remove set {}", mf.name),
                )
            });
            if x.clicked() {
                remove = Some(mi);
            }
            ui.label(format!("{} ({})", mf.name, mf.kind.name()));
            let span = (vm.range[1] - vm.range[0]).abs().max(1e-9);
            let vname = vm.name.clone();
            for (pi, p) in mf.params.iter_mut().enumerate() {
                let r = ui.add(egui::DragValue::new(p).speed(span * 0.005).max_decimals(4));
                let (val, mname) = (*p, &mf.name);
                r.widget_info(|| {
                    let mut i = egui::WidgetInfo::drag_value(true, val);
                    i.label = Some(format!("{vname} {mname} param {}", pi + 1));
                    i
                });
                if !p.is_finite() {
                    *p = 0.0;
                }
                *drag |= r.dragged();
            }
            ui.end_row();
        }
    });
    if let Some(mi) = remove
        && let Some(n) = edited.remove_mf(k, mi)
    {
        *note = Some(format!("removed a set and the {n} rules that used it"));
    }
    if ui.button("add set").clicked() {
        edited.add_mf(k);
    }
    if let Some((x, out, j)) = inputs {
        ui.label(format!(
            "at t = {:.0} ms, joint {j}: e = {:.3}, Δe = {:.3} -> out = {}",
            app.cursor_ms(),
            x[0],
            x[1],
            fmt(out)
        ));
    }
}

/// The rule grid and the transfer surface.
fn rules_column(ui: &mut Ui, fis: &Fis, edited: &mut Fis, strengths: &[f64], inputs: AtCursor) {
    if fis.inputs.len() == 2 && !fis.outputs.is_empty() {
        ui.label(
            RichText::new("Rules: input 1 sets (rows) x input 2 sets (columns) -> output set")
                .strong(),
        );
        egui::ScrollArea::horizontal()
            .id_salt("rule grid")
            .show(ui, |ui| rule_grid(ui, edited, strengths));
        ui.label(RichText::new("Transfer surface (input 1 -> x, input 2 -> y)").strong());
        surface(ui, fis, inputs.map(|i| i.0));
    } else {
        ui.label("rule grid and surface need two inputs");
    }
}

fn var(f: &Fis, k: usize) -> &crate::fuzzy::Variable {
    if k < f.inputs.len() {
        &f.inputs[k]
    } else {
        &f.outputs[k - f.inputs.len()]
    }
}
fn var_mut(f: &mut Fis, k: usize) -> &mut crate::fuzzy::Variable {
    let n = f.inputs.len();
    if k < n {
        &mut f.inputs[k]
    } else {
        &mut f.outputs[k - n]
    }
}

fn rule_grid(ui: &mut Ui, fis: &mut Fis, strengths: &[f64]) {
    let a: Vec<String> = fis.inputs[0].mfs.iter().map(|m| m.name.clone()).collect();
    let b: Vec<String> = fis.inputs[1].mfs.iter().map(|m| m.name.clone()).collect();
    let o: Vec<String> = fis.outputs[0].mfs.iter().map(|m| m.name.clone()).collect();
    egui::Grid::new("rules").striped(true).show(ui, |ui| {
        ui.label("");
        for nb in &b {
            ui.label(RichText::new(nb).strong());
        }
        ui.end_row();
        for (ia, na) in a.iter().enumerate() {
            ui.label(RichText::new(na).strong());
            for (ib, nb) in b.iter().enumerate() {
                let idx = fis.rules.iter().position(|r| {
                    r.antecedent.first() == Some(&(ia as i32 + 1))
                        && r.antecedent.get(1) == Some(&(ib as i32 + 1))
                });
                let cur = idx
                    .and_then(|r| fis.rules[r].consequent.first().copied())
                    .unwrap_or(0);
                let s = idx.and_then(|r| strengths.get(r).copied()).unwrap_or(0.0);
                let text = if cur > 0 {
                    o.get(cur as usize - 1).cloned().unwrap_or_default()
                } else {
                    "-".into()
                };
                let mut sel = cur;
                let fill = Color32::from_rgba_unmultiplied(
                    240,
                    160,
                    40,
                    (s.clamp(0.0, 1.0) * 200.0) as u8,
                );
                egui::Frame::new().fill(fill).show(ui, |ui| {
                    egui::ComboBox::from_id_salt(("rule", ia, ib))
                        .selected_text(text)
                        .width(46.0)
                        .show_ui(ui, |ui| {
                            ui.selectable_value(&mut sel, 0, "-");
                            for (k, n) in o.iter().enumerate() {
                                ui.selectable_value(&mut sel, k as i32 + 1, n);
                            }
                        })
                        .response
                        .on_hover_text(format!("firing strength at the cursor: {s:.3}"))
                        .widget_info(|| {
                            egui::WidgetInfo::labeled(
                                egui::Role::ComboBox,
                                true,
                                format!("rule {na} {nb}"),
                            )
                        });
                });
                if sel != cur {
                    match (idx, sel) {
                        (Some(r), 0) => {
                            fis.rules.remove(r);
                        }
                        (Some(r), s) => fis.rules[r].consequent = vec![s],
                        (None, s) if s > 0 => fis.rules.push(crate::fuzzy::Rule::new(
                            vec![ia as i32 + 1, ib as i32 + 1],
                            vec![s],
                        )),
                        _ => {}
                    }
                }
            }
            ui.end_row();
        }
    });
}

fn surface(ui: &mut Ui, fis: &Fis, at: Option<[f64; 2]>) {
    let n = 25;
    let Ok(mut ev) = fis.compile() else { return };
    let Ok(s) = ev.surface(0, 1, 0, n, &[0.0, 0.0]) else {
        return;
    };
    let (lo, hi) =
        s.z.iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
    let side = ui.available_width().min(260.0);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::hover());
    let p = ui.painter_at(rect);
    let cell = side / n as f32;
    for j in 0..n {
        for i in 0..n {
            let v = s.z[j * n + i];
            let f = if v.is_finite() && hi > lo {
                ((v - lo) / (hi - lo)) as f32
            } else {
                0.5
            };
            let c = Color32::from_rgb(
                (40.0 + 215.0 * f) as u8,
                (60.0 + 80.0 * (1.0 - (2.0 * f - 1.0).abs())) as u8,
                (255.0 * (1.0 - f)) as u8,
            );
            let min = egui::pos2(
                rect.left() + i as f32 * cell,
                rect.bottom() - (j + 1) as f32 * cell,
            );
            p.rect_filled(
                egui::Rect::from_min_size(min, egui::vec2(cell + 0.5, cell + 0.5)),
                0.0,
                c,
            );
        }
    }
    if let Some(a) = at {
        let (x0, x1) = (s.xs[0], s.xs[n - 1]);
        let (y0, y1) = (s.ys[0], s.ys[n - 1]);
        let fx = ((a[0] - x0) / (x1 - x0)).clamp(0.0, 1.0) as f32;
        let fy = ((a[1] - y0) / (y1 - y0)).clamp(0.0, 1.0) as f32;
        let c = egui::pos2(rect.left() + fx * side, rect.bottom() - fy * side);
        p.circle_stroke(c, 5.0, egui::Stroke::new(2.0, Color32::WHITE));
    }
    ui.small(format!(
        "output from {} (blue) to {} (red)",
        fmt(lo),
        fmt(hi)
    ));
}

/// The panels' run for headless use: one frame of the workbench, for tests.
pub fn run_frame(ui: &mut Ui, app: &mut App) {
    let mut v = View3d::default();
    workbench(ui, app, &mut v);
}

/// The run shown, for tests.
pub fn current(app: &App) -> Option<&RunResult> {
    app.run.as_ref()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec_with(n: usize) -> Recording {
        Recording {
            t: (0..n).map(|i| i as f64 * 1e-3).collect(),
            ..Default::default()
        }
    }

    fn pts(p: PlotPoints<'static>) -> Vec<[f64; 2]> {
        p.points().iter().map(|q| [q.x, q.y]).collect()
    }

    #[test]
    fn series_keeps_every_sample_when_there_is_room() {
        let rec = rec_with(100);
        let all = Win {
            x0_ms: f64::NEG_INFINITY,
            x1_ms: f64::INFINITY,
            px: 500,
            y_span: 0.0,
            py: 0.0,
        };
        let bumpy = |i: usize| {
            if i == 7 {
                f64::NAN
            } else {
                (i % 2) as f64 * 10.0
            }
        };
        let p = pts(series(&rec, all, bumpy));
        assert_eq!(p.len(), 99, "the NaN sample is left out, the rest kept");
        assert_eq!(p[7], [8.0, 0.0]);
        // A straight line is one segment, a constant two points.
        assert_eq!(pts(series(&rec, all, |i| 2.0 * i as f64)).len(), 2);
        assert_eq!(pts(series(&rec, all, |_| 3.0)), [[0.0, 3.0], [99.0, 3.0]]);
    }

    #[test]
    fn series_decimates_to_the_extremes_of_each_column() {
        let rec = rec_with(10_000);
        let y = |i: usize| match i {
            4321 => 50.0,
            8765 => -70.0,
            _ => (i as f64 * 0.01).sin(),
        };
        let w = Win {
            x0_ms: 0.0,
            x1_ms: 10_000.0,
            px: 200,
            y_span: 0.0,
            py: 0.0,
        };
        let p = pts(series(&rec, w, y));
        assert!(p.len() <= 400 && p.len() >= 4, "{}", p.len());
        assert!(p.contains(&[4321.0, 50.0]) && p.contains(&[8765.0, -70.0]));
        assert!(p.windows(2).all(|a| a[0][0] < a[1][0]), "in time order");
        // Zoomed in 100x: the visible part gets its own columns (here every sample), and the
        // whole recording is still given, so automatic bounds never shrink onto a part
        let zoom = Win {
            x0_ms: 4300.0,
            x1_ms: 4400.0,
            px: 200,
            y_span: 0.0,
            py: 0.0,
        };
        let z = pts(series(&rec, zoom, y));
        // (the spike keeps its neighbours: it is drawn as the one-sample peak it is)
        for i in [4320usize, 4321, 4322] {
            assert!(
                z.contains(&[i as f64, y(i)]),
                "sample {i} of the zoomed view"
            );
        }
        // A first frame's bounds may be anything: the curve still spans the recording.
        let odd = Win {
            x0_ms: 0.0,
            x1_ms: 1.0,
            px: 200,
            y_span: 1e-6,
            py: 200.0,
        };
        let o = pts(series(&rec, odd, y));
        assert_eq!((o[0][0], o[o.len() - 1][0]), (0.0, 9999.0));
    }

    #[test]
    fn simplified_curves_stay_within_half_a_pixel() {
        let (sx, sy) = (0.3, 40.0);
        let orig: Vec<[f64; 2]> = (0..2000)
            .map(|i| {
                let x = i as f64;
                [x, (x * 0.01).sin() + 0.2 * (x * 0.05).cos()]
            })
            .collect();
        let mut s = orig.clone();
        simplify(&mut s, sx, sy, 0.5);
        assert!(s.len() < orig.len() / 4, "{} of {}", s.len(), orig.len());
        assert_eq!((s[0], s[s.len() - 1]), (orig[0], orig[1999]));
        // Every original point is near the simplified polyline (in px).
        let mut k = 0;
        for p in &orig {
            while k + 1 < s.len() - 1 && s[k + 1][0] <= p[0] {
                k += 1;
            }
            let (a, b) = (s[k], s[k + 1]);
            let t = ((p[0] - a[0]) / (b[0] - a[0])).clamp(0.0, 1.0);
            let y = a[1] + t * (b[1] - a[1]);
            assert!(
                ((y - p[1]) * sy).abs() <= 0.5 + 1e-9,
                "at x = {}: {} px",
                p[0],
                (y - p[1]) * sy
            );
        }
    }
}
