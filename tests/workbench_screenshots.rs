//! Screenshots of the workbench for the guide (issue 22): the plots and fuzzy tabs at 1280×800,
//! rendered headless by egui_kittest on wgpu (lavapipe in CI), checked to be drawn (not blank,
//! panels and text present), and written to `docs/figures/workbench_*.png` when
//! `HALFSTEP_BLESS=1` (the guide shows those files). The 3D view is the renderer's texture,
//! which only the window registers: these pictures show the panels; the 3D view has its own
//! offscreen figures (`halfstep screenshot`, `figures`). With no adapter the test prints
//! "skipped" and passes, unless `HALFSTEP_REQUIRE_ADAPTER=1`.
#![cfg(feature = "gui")]

mod common;

use egui_kittest::Harness;
use halfstep::workbench::{App, Tab, ui};

fn render(tab: Tab) -> Option<image::RgbaImage> {
    let mut app = App::paper();
    app.tab = tab;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .with_step_dt(1.0 / 60.0)
        .wgpu()
        .build_ui_state(|ui, app: &mut App| ui::run_frame(ui, app), app);
    h.run();
    h.state_mut().cursor = 250;
    h.run();
    match h.render() {
        Ok(img) => Some(img),
        Err(e) => {
            if std::env::var("HALFSTEP_REQUIRE_ADAPTER").as_deref() == Ok("1") {
                panic!("HALFSTEP_REQUIRE_ADAPTER=1 but the workbench did not render: {e}");
            }
            println!("skipped: no graphics adapter ({e})");
            None
        }
    }
}

#[test]
fn the_workbench_renders_headless_for_the_guide() {
    common::private_xdg_runtime_dir();
    for (tab, name) in [
        (Tab::Plots, "workbench_plots"),
        (Tab::Fuzzy, "workbench_fuzzy"),
    ] {
        let Some(img) = render(tab) else { return };
        assert!(
            img.width() >= 1280 && img.height() >= 800,
            "{}×{}",
            img.width(),
            img.height()
        );
        // Drawn: many distinct colours (plots, text, panels), not one background.
        let mut colours: Vec<u32> = img
            .pixels()
            .step_by(7)
            .map(|p| u32::from_le_bytes(p.0))
            .collect();
        colours.sort_unstable();
        colours.dedup();
        assert!(
            colours.len() > 200,
            "{name}: only {} colours: blank?",
            colours.len()
        );
        if std::env::var("HALFSTEP_BLESS").as_deref() == Ok("1") {
            let path =
                concat!(env!("CARGO_MANIFEST_DIR"), "/docs/figures/").to_string() + name + ".png";
            img.save(&path).unwrap();
            println!("wrote {path}");
        }
    }
}
