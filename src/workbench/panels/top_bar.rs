//! The top bar: the File and Edit menus, the typed-path field, the recovery prompt and the
//! status line; and the quit dialog.

use super::{ORANGE, RED};
use crate::workbench::{App, Status};
use egui::{RichText, Ui};

/// Whether a path is typed in the path field; else ask rfd (None when no dialog is available).
fn pick(app: &mut App, save: bool, what: &str, exts: &[&str]) -> Option<std::path::PathBuf> {
    let typed = app.typed_path.trim();
    if !typed.is_empty() {
        return Some(std::path::PathBuf::from(typed));
    }
    if cfg!(test) || app.no_dialog {
        app.status = Status::Error("type a path in the path field".into());
        return None;
    }
    let d = rfd::FileDialog::new().add_filter(what, exts);
    let r = if save { d.save_file() } else { d.pick_file() };
    if r.is_none() {
        app.status = Status::Info(
            "no file chosen (no dialog available? type a path in the path field)".into(),
        );
    }
    r
}

/// The top bar (menus, path field, title, recovery prompt, status line).
pub fn ui(ui: &mut Ui, app: &mut App) {
    // A running animation export: keep the status line's frame count moving.
    if app.poll_animation_export().is_some() {
        ui.ctx()
            .request_repaint_after(std::time::Duration::from_millis(100));
    }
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
            if ui
                .add_enabled(
                    !app.animation.running(),
                    egui::Button::new("Export animation of the selected range..."),
                )
                .on_hover_text(
                    "the 3D view over the range set in the time panel, at the playback speed: \
                     .gif, or .png for a numbered PNG sequence",
                )
                .clicked()
                && let Some(p) = pick(app, true, "GIF or PNG sequence", &["gif", "png"])
            {
                app.start_animation_export(&p);
            }
            ui.horizontal(|ui| {
                let a = &mut app.animation;
                ui.label("animation");
                ui.add(
                    egui::DragValue::new(&mut a.size.0)
                        .range(16..=8192)
                        .suffix(" px"),
                );
                ui.label("x");
                ui.add(
                    egui::DragValue::new(&mut a.size.1)
                        .range(16..=8192)
                        .suffix(" px"),
                );
                ui.add(
                    egui::DragValue::new(&mut a.fps)
                        .range(1.0..=120.0)
                        .suffix(" fps"),
                );
            });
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
        ui.menu_button("Help", help_menu);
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
                if let Ok(sc) = crate::scenario::Scenario::load_recovery(&p)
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
    let color = match app.status {
        Status::Error(_) => RED,
        Status::Warning(_) => ORANGE,
        Status::Info(_) => ui.visuals().text_color(),
    };
    ui.colored_label(color, app.status.to_string());
}

/// The "unsaved edits" dialog shown when a quit was requested with unsaved edits.
pub fn quit_dialog(ui: &mut Ui, app: &mut App) {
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

/// The guide's workbench page in this source tree (the tour, every panel).
fn guide_page() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/guide/workbench.md")
}

/// The Help menu: the keys and gestures, and the guide's workbench page (its 5-minute tour).
fn help_menu(ui: &mut Ui) {
    ui.label(RichText::new("Keys and gestures").strong());
    egui::Grid::new("help keys").striped(true).show(ui, |ui| {
        for (key, place, what) in crate::workbench::ui::KEYS {
            ui.label(key);
            ui.label(place);
            ui.label(what);
            ui.end_row();
        }
    });
    ui.separator();
    let page = guide_page();
    ui.label("The 5-minute tour and every panel: the guide's workbench page");
    if ui.button("Open the guide's workbench page").clicked() {
        ui.ctx()
            .open_url(egui::OpenUrl::new_tab(format!("file://{}", page.display())));
    }
    ui.small(page.display().to_string());
    ui.small("Headless: `halfstep screenshot` and `halfstep figures` render without a window.");
}
