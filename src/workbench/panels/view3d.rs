//! The 3D view: camera presets framed on the whole run ([`crate::workbench::framing`]), the
//! rendered picture (a texture from the window layer), orbit,
//! pan and zoom.

use super::RED;
use crate::workbench::App;
use crate::workbench::ui::View3d;
use egui::{Color32, Ui};

/// The 3D view tab.
pub fn ui(ui: &mut Ui, app: &mut App, view: &mut View3d) {
    ui.horizontal(|ui| {
        for v in [
            crate::scene::View::Perspective,
            crate::scene::View::Sagittal,
            crate::scene::View::Frontal,
            crate::scene::View::Top,
        ] {
            if ui.button(v.name()).clicked() {
                app.framing.choose(v);
                app.scene_dirty = true;
            }
        }
        ui.small("drag: orbit · right/middle drag: pan · scroll: zoom");
    });
    if app
        .run
        .as_ref()
        .is_some_and(|r| crate::pose::is_walk(&r.rec))
    {
        walk_legend(ui);
    }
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
    // The default framing keeps the whole run in view at this aspect (until the user moves).
    if app.apply_framing(f64::from(want[0]) / f64::from(want[1])) {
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
        app.framing.auto = false;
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
            app.framing.auto = false;
            app.camera.zoom((-f64::from(s) * 0.002).exp());
            app.scene_dirty = true;
        }
    }
    if let Some(r) = &app.run
        && (r.lost.is_some_and(|l| app.cursor >= l)
            || r.fall_sample().is_some_and(|f| app.cursor >= f))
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

/// The legend of what a walk adds to the picture: its planned and actual footholds and each
/// step's one-step capture landing (a cross; the scene palette's colours).
fn walk_legend(ui: &mut Ui) {
    let p = crate::scene::Palette::default();
    let c = |c: crate::scene::Rgba| {
        let [r, g, b] = [0, 1, 2].map(|k| (c[k].clamp(0.0, 1.0) * 255.0).round() as u8);
        Color32::from_rgb(r, g, b)
    };
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 12.0;
        ui.small("walk:");
        for (name, col) in [
            ("planned foothold (ring)", p.foothold_planned),
            ("actual foothold (disc)", p.foothold_actual),
            ("one-step capture landing", p.capture_landing),
        ] {
            ui.label(egui::RichText::new(name).color(c(col)).small().strong());
        }
        ui.small("(world frame; the body walks on through its step frames)");
    });
}
