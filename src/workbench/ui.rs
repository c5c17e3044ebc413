//! The workbench's egui layer: the whole frame laid out from the panels of
//! [`super::panels`], the keyboard shortcuts, and what the window hands the 3D view. No window
//! or GPU here: the 3D view arrives as an egui texture id (or none, in tests), and the window
//! layer renders into it.

use super::panels::{self, toggle_play};
use super::{App, RunResult, Tab};
use egui::Ui;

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

/// The keys and gestures of the workbench (key or gesture, where, what): the Help menu lists
/// them and the guide's workbench page has the same table (tested).
pub const KEYS: [(&str, &str, &str); 13] = [
    (
        "Left / Right arrow",
        "anywhere but a text field",
        "one sample back / forward (stops playback)",
    ),
    (
        "Home / End",
        "anywhere but a text field",
        "first / last sample",
    ),
    ("Space", "anywhere but a text field", "play / pause"),
    ("Ctrl+Z / Ctrl+Shift+Z", "anywhere", "undo / redo an edit"),
    ("drag", "3D view", "orbit"),
    ("right-drag", "3D view", "pan"),
    ("scroll", "3D view", "zoom"),
    (
        "drag",
        "a time plot",
        "pan the time axis (all plots follow)",
    ),
    (
        "Ctrl+scroll, or a box dragged with the right button",
        "a time plot",
        "zoom the time axis",
    ),
    (
        "double click",
        "a time plot",
        "reset to the whole half-step",
    ),
    ("click", "a time plot", "move the cursor"),
    (
        "drag a set",
        "Fuzzy tab, a membership-function plot",
        "move the set",
    ),
    (
        "Shift-drag or right-drag a set",
        "Fuzzy tab",
        "widen or narrow it",
    ),
];

/// Draws the whole workbench into `ui` (the root ui of a pass).
pub fn workbench(ui: &mut Ui, app: &mut App, view: &mut View3d) {
    shortcuts(ui, app);
    egui::Panel::top("menu").show(ui, |ui| panels::top_bar::ui(ui, app));
    egui::Panel::bottom("time")
        .resizable(false)
        .show(ui, |ui| panels::time::ui(ui, app));
    app.layout.left_px = side_panel(
        ui,
        egui::Panel::left("scenario"),
        app.layout.left_px,
        |ui| panels::scenario::ui(ui, app),
    );
    app.layout.right_px = side_panel(
        ui,
        egui::Panel::right("metrics"),
        app.layout.right_px,
        |ui| panels::metrics::ui(ui, app, view),
    );
    egui::CentralPanel::default().show(ui, |ui| {
        ui.horizontal(|ui| {
            for t in Tab::ALL {
                ui.selectable_value(&mut app.tab, t, t.label());
            }
        });
        ui.separator();
        match app.tab {
            Tab::View3d => panels::view3d::ui(ui, app, view),
            Tab::Plots => panels::plots::ui(ui, app),
            Tab::Fuzzy => panels::fuzzy::ui(ui, app),
        }
    });
    if app.confirm_quit {
        panels::top_bar::quit_dialog(ui, app);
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

/// The panels' run for headless use: one frame of the workbench, for tests.
pub fn run_frame(ui: &mut Ui, app: &mut App) {
    let mut v = View3d::default();
    workbench(ui, app, &mut v);
}

/// The run shown, for tests.
pub fn current(app: &App) -> Option<&RunResult> {
    app.run.as_ref()
}
