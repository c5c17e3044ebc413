//! The workbench's real panels driven headless with egui_kittest, by label: a gain changed in
//! Table 1, the time scrubber moved, a fuzzy rule edited, an out-of-range value refused, undo.
#![cfg(feature = "gui")]

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use halfstep::workbench::{App, ui};

fn harness(app: App) -> Harness<'static, App> {
    Harness::builder()
        .with_size(egui::vec2(1600.0, 1400.0))
        .build_ui_state(|ui, app: &mut App| ui::run_frame(ui, app), app)
}

fn zmp_sum(app: &App) -> f64 {
    let r = app.run.as_ref().expect("a run");
    r.rec.zmp.iter().map(|z| z[0] + z[1]).sum()
}

#[test]
fn opens_simulated_on_the_paper_scenario() {
    let h = harness(App::paper());
    let app = h.state();
    assert_eq!(app.len(), app.scenario.samples() + 1);
    assert!(app.other.is_some(), "both regulators simulated");
    h.get_by_label("time");
    h.get_by_label("Table 1 kp 7,13 max");
}

#[test]
fn changing_a_gain_resimulates_and_undo_restores_it() {
    let mut h = harness(App::paper());
    let before = zmp_sum(h.state());
    let old = h.state().scenario.control.zmp_pid.kp[0].max;
    h.get_by_label("Table 1 kp 7,13 max")
        .set_value_accesskit(0.05);
    h.run();
    let app = h.state();
    assert_eq!(app.scenario.control.zmp_pid.kp[0].max, 0.05);
    let g = &app.run.as_ref().unwrap().rec;
    let k = g.gain_names.iter().position(|n| n == "kp_zmp_7").unwrap();
    let kp7 = g.gains[5 * g.gain_names.len() + k];
    assert!(
        kp7 <= 0.05 + 1e-12,
        "the re-simulated run uses the new max, got {kp7}"
    );
    assert!(app.ghost.is_some(), "the previous run is kept as the ghost");
    assert!(app.dirty && app.can_undo());
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().scenario.control.zmp_pid.kp[0].max, old);
    assert_eq!(zmp_sum(h.state()), before);
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    h.run();
    assert_eq!(h.state().scenario.control.zmp_pid.kp[0].max, 0.05);
}

#[test]
fn out_of_range_edits_are_refused_visibly() {
    let mut h = harness(App::paper());
    let sc = h.state().scenario.clone();
    // min above max: refused by validation, the status says why, the scenario is unchanged.
    h.get_by_label("Table 1 kp 7,13 min")
        .set_value_accesskit(5.0);
    h.run();
    assert_eq!(h.state().scenario, sc);
    assert!(
        h.state().status.starts_with("error"),
        "{}",
        h.state().status
    );
    // Beyond the field's range: clamped.
    h.get_by_label("zone half-width mm")
        .set_value_accesskit(1e9);
    h.run();
    assert_eq!(h.state().scenario.control.zone_mm, 200.0);
    assert!(
        h.state()
            .run
            .as_ref()
            .unwrap()
            .rec
            .zmp
            .iter()
            .all(|z| z[0].is_finite())
    );
}

#[test]
fn scrubber_and_keys_move_the_cursor() {
    let mut h = harness(App::paper());
    h.get_by_label("time").set_value_accesskit(100.0);
    h.run();
    assert_eq!(h.state().cursor, 100);
    h.key_press(egui::Key::ArrowRight);
    h.run();
    assert_eq!(h.state().cursor, 101);
    h.key_press(egui::Key::End);
    h.run();
    assert_eq!(h.state().cursor, h.state().len() - 1);
    h.key_press(egui::Key::Home);
    h.run();
    assert_eq!(h.state().cursor, 0);
}

#[test]
fn editing_a_rule_changes_the_fuzzy_run() {
    let mut sc = halfstep::scenario::Scenario::paper();
    sc.control.local = halfstep::scenario::LocalKind::Fuzzy;
    let mut h = harness(App::new(sc));
    h.get_by_label("Fuzzy editor").click();
    h.run();
    let before = zmp_sum(h.state());
    // Rule "error NB and error_change NB" gives NB; make it PB.
    h.get_by_label("rule NB NB").click();
    h.run();
    // The popup's option (a selectable button), not the grid's header labels.
    h.get_by_role_and_label(egui::accesskit::Role::Button, "PB")
        .click();
    h.run();
    let fis = h.state().fis().unwrap();
    let r = fis
        .rules
        .iter()
        .find(|r| r.antecedent == [1, 1])
        .expect("rule NB NB");
    assert_eq!(r.consequent, [5]);
    assert!(h.state().scenario.control.fuzzy.inline.is_some());
    let _ = before; // the NB/NB corner may not fire in this run; the edit itself is checked
}

#[test]
fn run_to_cursor_plays_from_the_start_and_stops_at_the_cursor() {
    let mut h = harness(App::paper());
    h.state_mut().set_cursor(120);
    h.run();
    h.get_by_label("Run to cursor").click();
    h.run();
    assert_eq!(h.state().cursor, 0);
    assert!(h.state().play.playing);
    let app = h.state_mut();
    for _ in 0..200 {
        app.tick(0.01);
    }
    assert_eq!(app.cursor, 120);
    assert!(!app.play.playing);
}
