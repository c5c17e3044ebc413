//! The time panel: playback, the scrubber with its markers, the selected range.

use super::{ORANGE, RED, num, toggle_play};
use crate::workbench::{App, SPEEDS};
use egui::{Color32, RichText, Ui};

/// The time panel (bottom).
pub fn ui(ui: &mut Ui, app: &mut App) {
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
    markers(ui, app, n);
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

/// The accessible label of the marker strip starts with this; it then lists the markers
/// ("heel strike 1 at 412 ms; fell at 725 ms (step 2): …").
pub const MARKERS_LABEL: &str = "time markers";

/// The strip under the scrubber: the selected range, where the ZMP left the zone, double
/// support (a walk: each heel strike, and the fall), balance lost, the cursor; a click moves the
/// cursor. `n` > 0 samples. Its accessible label lists the markers ([`MARKERS_LABEL`]).
fn markers(ui: &mut Ui, app: &mut App, n: usize) {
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
    let mut said: Vec<String> = Vec::new();
    let ms = |i: usize| i as f64 * app.dt() * 1e3;
    if let Some(run) = &app.run {
        let walk = crate::pose::is_walk(&run.rec);
        if let Some(i) = run.left_zone {
            said.push(format!("ZMP left the zone at {:.0} ms", ms(i)));
            p.vline(x_of(i), rect.y_range(), egui::Stroke::new(2.0, ORANGE));
            p.text(
                egui::pos2(x_of(i) + 3.0, rect.center().y),
                egui::Align2::LEFT_CENTER,
                "ZMP left the zone",
                egui::FontId::proportional(10.0),
                ORANGE,
            );
        }
        let green = Color32::from_rgb(90, 190, 90);
        // A walk: a marker at every heel strike (the support exchange) and at the fall.
        for (k, i) in run.heel_strikes() {
            p.vline(x_of(i), rect.y_range(), egui::Stroke::new(2.0, green));
            p.text(
                egui::pos2(x_of(i) - 3.0, rect.center().y),
                egui::Align2::RIGHT_CENTER,
                format!("heel strike {k}"),
                egui::FontId::proportional(10.0),
                green,
            );
            said.push(format!("heel strike {k} at {:.0} ms", ms(i)));
        }
        if let (Some(i), Some(f)) = (run.fall_sample(), &run.rec.fall) {
            p.vline(x_of(i), rect.y_range(), egui::Stroke::new(3.0, RED));
            p.text(
                egui::pos2(x_of(i) - 3.0, rect.center().y),
                egui::Align2::RIGHT_CENTER,
                "fell",
                egui::FontId::proportional(10.0),
                RED,
            );
            said.push(format!(
                "fell at {:.0} ms (step {}): {}",
                ms(i),
                f.step,
                f.why
            ));
        }
        if let Some(i) = run
            .double_support
            .or(run.double_support_ref)
            .filter(|_| !walk)
        {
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
            said.push(format!("double support at {:.0} ms", ms(i)));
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
            said.push(format!("balance lost at {:.0} ms", ms(i)));
        }
    }
    let label = format!("{MARKERS_LABEL}: {}", said.join("; "));
    resp.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, &label));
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
}
