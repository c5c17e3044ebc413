//! The workbench's real panels driven headless with egui_kittest, by label: a gain changed in
//! Table 1, the time scrubber moved, a fuzzy rule edited, an out-of-range value refused, undo.
#![cfg(feature = "gui")]

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use halfstep::workbench::{App, Status, ui};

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
    // The half-step runs to the swing foot's touch-down (the end, unless it lands early).
    let td = app.run.as_ref().unwrap().double_support;
    assert_eq!(app.len(), td.map_or(app.scenario.samples(), |i| i) + 1);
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
        matches!(h.state().status, Status::Error(_)),
        "{:?}",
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
    let rules_before = h.state().fis().unwrap().rules.clone();
    // Rule "error ZE and error_change ZE" (it fires whenever the joint is near its reference,
    // so from the start of the half-step): make it give PB.
    h.get_by_label("rule ZE ZE").click();
    h.run();
    // The popup's option (a selectable button), not the grid's header labels.
    h.get_by_role_and_label(egui::accesskit::Role::Button, "PB")
        .click();
    h.run();
    let fis = h.state().fis().unwrap();
    let pb = fis.outputs[0]
        .mfs
        .iter()
        .position(|m| m.name == "PB")
        .unwrap() as i32
        + 1;
    let ze = |v: &halfstep::fuzzy::Variable| {
        v.mfs.iter().position(|m| m.name == "ZE").unwrap() as i32 + 1
    };
    let (a, b) = (ze(&fis.inputs[0]), ze(&fis.inputs[1]));
    let r = fis
        .rules
        .iter()
        .find(|r| r.antecedent == [a, b])
        .expect("rule ZE ZE");
    assert_eq!(r.consequent, [pb]);
    let changed: Vec<_> = fis
        .rules
        .iter()
        .filter(|r| !rules_before.contains(r))
        .collect();
    assert_eq!(changed.len(), 1, "only that rule changed: {changed:?}");
    assert!(h.state().scenario.control.fuzzy.inline.is_some());
    assert_eq!(
        h.state().run.as_ref().unwrap().kind,
        halfstep::scenario::LocalKind::Fuzzy
    );
    assert_ne!(
        zmp_sum(h.state()),
        before,
        "the fuzzy run was re-simulated with the new rule"
    );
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

/// Presses at `from`, moves in steps to `to` and releases, with `modifiers` held.
fn drag(
    h: &mut Harness<'static, App>,
    from: egui::Pos2,
    to: egui::Pos2,
    modifiers: egui::Modifiers,
) {
    h.event(egui::Event::ModifiersChanged(modifiers));
    h.event(egui::Event::PointerMoved(from));
    h.run();
    h.event(egui::Event::PointerButton {
        pos: from,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers,
    });
    h.run();
    for k in 1..=5 {
        let p = from + (to - from) * (k as f32 / 5.0);
        h.event(egui::Event::PointerMoved(p));
        h.run();
    }
    h.event(egui::Event::PointerButton {
        pos: to,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers,
    });
    h.run();
    h.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    h.run();
}

fn fuzzy_harness() -> Harness<'static, App> {
    let mut sc = halfstep::scenario::Scenario::paper();
    sc.control.local = halfstep::scenario::LocalKind::Fuzzy;
    let mut h = harness(App::new(sc));
    h.get_by_label("Fuzzy editor").click();
    h.run();
    h
}

#[test]
fn dragging_a_membership_function_moves_or_widens_it_in_one_undo_step() {
    let mut h = fuzzy_harness();
    let fis0 = h.state().fis().unwrap();
    let ze0 = fis0.inputs[0].mfs[2].clone();
    assert_eq!(ze0.name, "ZE");
    let zmp0 = zmp_sum(h.state());
    let r = h.get_by_label("membership functions plot").rect();
    // The middle of the universe at membership ~1: the top of the ZE curve.
    let at = egui::pos2(r.center().x, r.top() + 0.12 * r.height());
    drag(
        &mut h,
        at,
        at + egui::vec2(60.0, 0.0),
        egui::Modifiers::NONE,
    );
    let fis1 = h.state().fis().unwrap();
    let ze1 = &fis1.inputs[0].mfs[2];
    let moved = ze1.centre().unwrap() - ze0.centre().unwrap();
    let span = fis0.inputs[0].range[1] - fis0.inputs[0].range[0];
    assert!(
        moved > 0.05 * span && moved < 0.5 * span,
        "ZE moved right by {moved} (universe {span})"
    );
    assert_eq!(ze1.params[0], ze0.params[0], "the width is kept");
    for i in [0, 1, 3, 4] {
        assert_eq!(
            fis1.inputs[0].mfs[i], fis0.inputs[0].mfs[i],
            "set {i} untouched"
        );
    }
    assert_ne!(zmp_sum(h.state()), zmp0, "the fuzzy run was re-simulated");
    // One undo step for the whole gesture.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().fis().unwrap().inputs[0].mfs[2], ze0);
    assert_eq!(zmp_sum(h.state()), zmp0);

    // Shift+drag to the right widens about the centre.
    drag(
        &mut h,
        at,
        at + egui::vec2(40.0, 0.0),
        egui::Modifiers::SHIFT,
    );
    let ze2 = h.state().fis().unwrap().inputs[0].mfs[2].clone();
    assert!(
        ze2.params[0] > 1.2 * ze0.params[0],
        "sigma {} -> {}",
        ze0.params[0],
        ze2.params[0]
    );
    assert!((ze2.centre().unwrap() - ze0.centre().unwrap()).abs() < 1e-12);
}

#[test]
fn sets_can_be_added_and_removed_with_their_rules() {
    let mut h = fuzzy_harness();
    assert_eq!(h.state().fis().unwrap().rules.len(), 25);
    h.get_by_label("remove set NS").click();
    h.run();
    let f = h.state().fis().unwrap();
    assert_eq!(f.inputs[0].mfs.len(), 4);
    assert_eq!(f.rules.len(), 20, "the rules using NS went with it");
    assert!(
        h.state().status.text().contains("5 rules"),
        "{:?}",
        h.state().status
    );
    h.get_by_label("add set").click();
    h.run();
    let f = h.state().fis().unwrap();
    assert_eq!(f.inputs[0].mfs.len(), 5);
    assert_eq!(f.inputs[0].mfs[4].name, "S1");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    let f = h.state().fis().unwrap();
    assert_eq!((f.inputs[0].mfs.len(), f.rules.len()), (5, 25));
    assert_eq!(f.inputs[0].mfs[1].name, "NS");
}

#[test]
fn panel_sizes_and_ab_choice_persist_through_the_settings() {
    let mut h = harness(App::paper());
    h.run();
    let first = h.state().layout;
    assert!(
        first.left_px >= 300.0 && first.right_px >= 250.0,
        "{first:?}"
    );
    // What a user resized to, saved and read back by a new workbench.
    let mut s = h.state().settings();
    s.panels = Some((first.left_px + 90.0, first.right_px + 40.0));
    s.ghost = Some((false, halfstep::workbench::files::GhostStyle::Ghost));
    s.window = Some((1440.0, 900.0));
    let json = serde_json::to_string(&s).unwrap();
    let mut app = App::paper();
    app.apply_settings(&serde_json::from_str(&json).unwrap());
    assert_eq!(app.layout.window, Some((1440.0, 900.0)));
    assert!(!app.show_ghost);
    assert_eq!(app.ghost_style, halfstep::scene::BodyStyle::Ghost);
    let mut h2 = harness(app);
    h2.run();
    let second = h2.state().layout;
    assert!(
        (second.left_px - first.left_px - 90.0).abs() < 2.0
            && (second.right_px - first.right_px - 40.0).abs() < 2.0,
        "{first:?} -> {second:?}"
    );
    // Nonsense in the file is ignored, not applied.
    let mut app = App::paper();
    let mut bad = s.clone();
    bad.panels = Some((f32::NAN, -5.0));
    bad.window = Some((1.0, 1e9));
    app.apply_settings(&bad);
    assert_eq!(app.layout, halfstep::workbench::Layout::default());
    assert!(
        matches!(&app.status, Status::Warning(w) if w.contains("panels") && w.contains("window")),
        "{:?}",
        app.status
    );
    // In the file: an unknown key, a broken field and a misspelt tab are each ignored with a
    // warning; the rest still applies.
    let text = r#"{"panels": [400.0, 300.0], "tab": "Nowhere", "camera": "wide", "zoom": 3}"#;
    let (parsed, warnings) = halfstep::workbench::files::parse_settings(text);
    assert_eq!(parsed.panels, Some((400.0, 300.0)));
    assert_eq!((parsed.tab, parsed.camera), (None, None));
    assert_eq!(warnings.len(), 3, "{warnings:?}");
    assert!(
        warnings.iter().any(|w| w.contains("`zoom`")),
        "{warnings:?}"
    );
    let (d, w) = halfstep::workbench::files::parse_settings("not json");
    assert!(d.panels.is_none() && w.len() == 1, "{w:?}");
}

#[test]
fn the_timeline_knows_where_double_support_starts() {
    // Perturbed, the swing foot lands early and the half-step ends there.
    let app = App::paper();
    let r = app.run.as_ref().unwrap();
    let n = r.rec.len();
    assert_eq!(
        r.double_support,
        Some(n - 1),
        "the run ends at its touch-down"
    );
    assert!(n - 1 < app.scenario.samples());
    // Unperturbed, it lands as planned: at the end of the half-step.
    let mut sc = halfstep::scenario::Scenario::paper();
    sc.perturbation.offsets_deg.clear();
    let app = App::new(sc);
    let r = app.run.as_ref().unwrap();
    assert_eq!(r.double_support, None);
    assert_eq!(r.double_support_ref, Some(app.scenario.samples()));
    assert_eq!(r.rec.len(), app.scenario.samples() + 1);
}

#[test]
fn firing_is_shown_for_every_regulated_joint() {
    let mut h = fuzzy_harness();
    let joints = h.state().scenario.control.local_joints.clone();
    assert!(joints.len() >= 2);
    h.state_mut().set_cursor(100);
    h.run();
    for j in &joints {
        h.get_by_label(&format!("firing joint {j}"));
    }
    let last = *joints.last().unwrap();
    h.get_by_label(&format!("firing joint {last}")).click();
    h.run();
    assert_eq!(h.state().fuzzy_joint, joints.len() - 1);
    // Every joint's row names its strongest rule and strength ("A & B -> C  (0.83)").
    assert!(h.query_by_label("none fires").is_none());
    assert_eq!(
        h.query_all_by_label_contains("  (0.").count()
            + h.query_all_by_label_contains("  (1.").count(),
        joints.len()
    );
}

#[test]
fn csv_of_the_selected_range_and_a_pinned_ab_run() {
    let mut h = harness(App::paper());
    h.get_by_label("range from ms").set_value_accesskit(100.0);
    h.run();
    h.get_by_label("range to ms").set_value_accesskit(200.0);
    h.run();
    let dt_ms = h.state().dt() * 1e3;
    let want = (100.0 / dt_ms).round() as usize..=(200.0 / dt_ms).round() as usize;
    assert_eq!(h.state().range, (*want.start(), *want.end()));
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (part, all) = (dir.join("range.csv"), dir.join("all.csv"));
    assert!(h.state_mut().export_csv(&part, true));
    assert!(h.state_mut().export_csv(&all, false));
    let rows = |p: &std::path::Path| {
        let s = std::fs::read_to_string(p).unwrap();
        let lines: Vec<String> = s.lines().map(String::from).collect();
        assert!(lines[0].starts_with("# halfstep") && lines[1].starts_with("t_s,"));
        lines[2..].to_vec()
    };
    let (r, a) = (rows(&part), rows(&all));
    assert_eq!(r.len(), want.clone().count());
    assert_eq!(a.len(), h.state().len());
    assert_eq!(
        r[0],
        a[*want.start()],
        "the range's rows are the recording's rows"
    );
    let t0: f64 = r[0].split(',').next().unwrap().parse().unwrap();
    assert!((t0 * 1e3 - 100.0).abs() < 1e-6, "{t0}");
    let _ = std::fs::remove_dir_all(&dir);

    // A pinned previous run stays while edits go on.
    h.get_by_label("keep it (edits no longer replace it)")
        .click();
    h.run();
    h.get_by_label("Table 1 kp 7,13 max")
        .set_value_accesskit(0.05);
    h.run();
    let pinned = zmp_sum_of(h.state().ghost.as_ref().unwrap());
    h.get_by_label("Table 1 kp 7,13 max")
        .set_value_accesskit(0.07);
    h.run();
    assert_eq!(zmp_sum_of(h.state().ghost.as_ref().unwrap()), pinned);
}

fn zmp_sum_of(r: &halfstep::workbench::RunResult) -> f64 {
    r.rec.zmp.iter().map(|z| z[0] + z[1]).sum()
}

#[test]
fn the_touch_down_end_can_be_switched_off() {
    let mut h = harness(App::paper());
    let n0 = h.state().len();
    assert!(n0 < h.state().scenario.samples() + 1);
    h.get_by_label("Body and timing").click();
    h.run();
    h.get_by_label("end at the swing foot's touch-down").click();
    h.run();
    let app = h.state();
    assert!(!app.scenario.timing.end_at_touchdown);
    assert_eq!(
        app.len(),
        app.scenario.samples() + 1,
        "runs to the duration"
    );
    let m = &app.run.as_ref().unwrap().metrics;
    assert!(
        m.swing_sole_min_mm < 0.0,
        "the foot goes through the ground"
    );
    assert!(app.can_undo());
}

#[test]
fn dragging_the_scrubber_with_the_pointer_moves_the_cursor() {
    let mut h = harness(App::paper());
    h.run();
    let r = h.get_by_label("time").rect();
    let n = h.state().len();
    // From the left end to 3/4 of the slider.
    let (from, to) = (
        egui::pos2(r.left() + 2.0, r.center().y),
        egui::pos2(r.left() + 0.75 * r.width(), r.center().y),
    );
    drag(&mut h, from, to, egui::Modifiers::NONE);
    let c = h.state().cursor;
    let want = 3 * (n - 1) / 4;
    assert!(
        c.abs_diff(want) <= n / 50,
        "cursor {c}, about {want} of {n}"
    );
    assert!(!h.state().play.playing);
    // Dragging back to the start.
    drag(
        &mut h,
        to,
        egui::pos2(r.left() - 20.0, r.center().y),
        egui::Modifiers::NONE,
    );
    assert_eq!(h.state().cursor, 0);
}

#[test]
fn an_unstable_gain_shows_a_lost_run_on_the_timeline() {
    let mut h = harness(App::paper());
    // A local PID stiffer than the ankle can bear without moving the ZMP off the sole.
    h.get_by_label("Table 2: local PID (Δu per rad)").click();
    h.run();
    let joints = {
        let j: Vec<String> = h.state().scenario.control.local_pid.kp[0]
            .joints
            .iter()
            .map(|j| j.to_string())
            .collect();
        j.join(",")
    };
    for field in ["max", "initial", "min"] {
        h.get_by_label(&format!("Table 2 kp {joints} {field}"))
            .set_value_accesskit(2000.0);
        h.run();
    }
    let app = h.state();
    assert_eq!(
        app.scenario.control.local_pid.kp[0].min, 2000.0,
        "{}",
        app.status
    );
    let r = app.run.as_ref().unwrap();
    let lost = r.lost.expect("balance lost");
    assert!(lost < r.rec.len(), "the marker sits inside the timeline");
    let out = r.outcome();
    assert!(
        out.starts_with("balance lost at t = ") || out.starts_with("diverged at t = "),
        "{out}"
    );
    assert!(app.status.text().contains(&out), "status: {:?}", app.status);
    // The outcome is a visible label of the metrics panel, and nothing on screen is NaN.
    h.get_by_label(&format!("PID: {out}"));
    assert!(h.query_by_label_contains("NaN").is_none());
}

#[test]
fn the_metrics_panel_compares_four_controllers_and_simulates_the_extra_two_lazily() {
    let mut app = App::paper();
    assert!(
        !app.ablation_cached(),
        "opening simulates only the two regulators"
    );
    let mut h = harness(app);
    h.run();
    // The columns carry the paper's names (the scenario panel's radio button is "PID" too).
    for col in ["baseline", "ZMP only", "PID", "fuzzy"] {
        assert!(h.query_all_by_label(col).count() >= 1, "column {col}");
    }
    for raw in ["zmp_only", "pid", "Pid", "Fuzzy: balance kept"] {
        assert!(h.query_by_label(raw).is_none(), "{raw} on screen");
    }
    h.get_by_label("PID: balance kept");
    // Every row has a unit where it has one, the effort in V²·s; none is empty.
    h.get_by_label("corrective effort Σ Δu² dt (V²·s)");
    assert!(h.query_by_label_contains("[]").is_none() && h.query_by_label_contains("()").is_none());
    // The rows are the library's table, the one the CLI prints too.
    for row in halfstep::metrics::rows() {
        h.get_by_label(&row.heading());
    }
    for row in [
        "ZMP ringing: 2nd difference RMS (mm)",
        "ZMP steps' lag-1 autocorrelation",
        "capture point: dev max (mm) / margin (mm)",
        "capture point left the region (s)",
        "perturbed error start -> end (deg)",
    ] {
        h.get_by_label(row);
    }
    assert!(h.query_by_label("...").is_none(), "every column is filled");
    app = h.into_state();
    assert!(app.ablation_cached(), "the panel simulated the extra runs");
    let [b, z] = app.ablation().expect("ablation").clone();
    let (b, z) = (b.expect("baseline runs"), z.expect("zmp_only runs"));
    let pid = &app.run.as_ref().unwrap().metrics;
    assert_ne!(b, z, "baseline and zmp_only are different runs");
    assert_ne!(&z, pid, "zmp_only is not the PID run");
    // An edit's re-simulation drops them and does not simulate them again.
    app.scenario.control.local_pid.kp[0].max += 1.0;
    assert!(app.resimulate());
    assert!(!app.ablation_cached());
}

/// A three-input system with a weighted (Takagi-Sugeno) output, written here as fuzzylite
/// writes its files.
const THREE_INPUTS_FLL: &str = "Engine: three
InputVariable: a
  range: 0 1
  term: lo Triangle 0 0 1
  term: hi Triangle 0 1 1
InputVariable: b
  range: 0 1
  term: lo Triangle 0 0 1
  term: hi Triangle 0 1 1
InputVariable: c
  range: 0 1
  term: mid Gaussian 0.5 0.2
OutputVariable: z
  range: 0 10
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  term: zero Constant 0
  term: sum Linear 1 2 3 0
RuleBlock:
  conjunction: Minimum
  rule: if a is lo and b is lo then z is zero
  rule: if a is hi and c is mid then z is sum
";

#[test]
fn a_three_input_sugeno_system_opens_for_viewing() {
    let p = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-ui-three-{}.fll", std::process::id()));
    std::fs::write(&p, THREE_INPUTS_FLL).unwrap();
    let mut app = App::paper();
    let regulator = app.fis().unwrap();
    assert!(app.import_fis(&p), "opened, not refused");
    assert!(matches!(&app.status, Status::Info(m) if m.contains("3 inputs")));
    assert_eq!(app.fis().unwrap(), regulator, "the regulator is unchanged");
    let mut h = harness(app);
    h.run();
    // Its membership functions are plotted, its rules listed (no grid for three inputs).
    h.get_by_label("membership functions plot");
    h.get_by_label("rule 1");
    h.get_by_label("rule 2");
    assert!(h.query_by_label("rule lo lo").is_none(), "no rule grid");
    h.get_by_label("output: z").click();
    h.run();
    assert_eq!(h.state().fuzzy_var, 3);
    h.get_by_label("close").click();
    h.run();
    assert!(h.state().fis_view.is_none());
    // Back to the regulator and its rule grid.
    h.get_by_label("rule ZE ZE");
}

/// Walking on (issue 19): the half-steps field of the scenario panel re-simulates as any edit
/// does, the run spans the walk, and the time panel marks each heel strike (and the fall).
#[test]
fn half_steps_walk_on_and_the_timeline_marks_the_heel_strikes() {
    use egui_kittest::kittest::NodeT;
    use halfstep::workbench::panels::time::MARKERS_LABEL;
    let mut h = harness(App::paper());
    let n1 = h.state().len();
    assert!(
        h.get_by_label_contains(MARKERS_LABEL)
            .accesskit_node()
            .label()
            .is_some_and(|l| !l.contains("heel strike")),
        "no heel strike on a single half-step"
    );
    h.get_by_label("Body and timing").click();
    h.run();
    h.get_by_label("half-steps to walk")
        .set_value_accesskit(2.0);
    h.run();
    h.run();
    let app = h.state();
    assert_eq!(app.scenario.timing.steps, 2);
    assert!(app.can_undo());
    let run = app.run.as_ref().unwrap();
    assert!(run.rec.steps.len() == 2, "step 2 begun");
    assert!(
        app.len() > n1,
        "the walk is longer: {} vs {n1} samples",
        app.len()
    );
    let strikes = run.heel_strikes();
    assert_eq!(strikes.first().map(|s| s.0), Some(1));
    assert_eq!(strikes[0].1, run.rec.steps[1].start_sample);
    let label = h
        .get_by_label_contains(MARKERS_LABEL)
        .accesskit_node()
        .label()
        .unwrap_or_default();
    assert!(label.contains("heel strike 1 at"), "{label}");
    if run.rec.fall.is_some() {
        assert!(label.contains("fell at"), "{label}");
    }
    // The default framing holds the whole walk: the posed body of every heel strike, in the world.
    let b = app.view_bounds();
    let mut data = halfstep::dynamics::Data::new(&run.model);
    let mut input = halfstep::scene::SceneInput::default();
    for &(_, i) in &strikes {
        halfstep::pose::scene_input_into(&run.model, &mut data, &run.rec, i, 5.0, &mut input);
        let s = halfstep::scene::Bounds::of_input(&input);
        for k in 0..3 {
            assert!(s.min[k] >= b.min[k] - 0.02 && s.max[k] <= b.max[k] + 0.02);
        }
    }
}

/// Every recorded ZMP's bits (a bit-for-bit comparison of two runs' recordings).
fn zmp_bits(r: &halfstep::workbench::RunResult) -> Vec<u64> {
    r.rec
        .zmp
        .iter()
        .flat_map(|z| [z[0].to_bits(), z[1].to_bits()])
        .collect()
}

#[test]
fn a_live_app_answers_edits_in_the_background_and_settles_on_the_latest() {
    let mut live = App::paper();
    live.go_live(None);
    let mut h = harness(live);
    // A drag: many values in a row, each returning at once; only the latest must be simulated.
    let fis = h.state().fis().unwrap();
    let mut last = fis.clone();
    for k in 1..=12 {
        let mut f = fis.clone();
        f.inputs[0].mfs[1].params[0] += 0.001 * k as f64;
        assert!(
            h.state_mut().set_fis(&f, true),
            "an edit is accepted at once"
        );
        last = f;
    }
    h.state_mut().end_gesture();
    h.run();
    h.state_mut().settle();
    let app = h.state();
    assert!(!app.sim_pending() && app.pending_ms().is_none(), "settled");
    assert_eq!(app.fis().unwrap(), last, "the scenario has the last value");
    assert!(app.can_undo(), "the drag is one undo step");
    // The runs shown are those of the last value, bit for bit as a synchronous App finds them.
    let sync = App::new(app.scenario.clone());
    let (a, b) = (app.run.as_ref().unwrap(), sync.run.as_ref().unwrap());
    assert_eq!(a.kind, b.kind);
    assert!(
        zmp_bits(a) == zmp_bits(b),
        "the main run is the latest value's"
    );
    let (a, b) = (app.other.as_ref().unwrap(), sync.other.as_ref().unwrap());
    assert!(
        zmp_bits(a) == zmp_bits(b),
        "the other run is the latest value's"
    );
}

#[test]
fn a_live_edit_keeps_the_previous_recording_until_its_own_is_taken() {
    let mut app = App::paper();
    app.go_live(None);
    let before = zmp_bits(app.run.as_ref().unwrap());
    let old = app.scenario.clone();
    app.scenario.control.zone_mm += 1.0;
    assert!(app.apply_edit(old, false));
    // Until poll/settle takes the answer the previous runs stay, and the App says it waits.
    assert!(app.sim_pending());
    assert!(
        zmp_bits(app.run.as_ref().unwrap()) == before,
        "still the previous run"
    );
    assert!(app.settle());
    assert!(!app.sim_pending());
    assert!(
        zmp_bits(app.run.as_ref().unwrap()) != before,
        "the zone edit's run"
    );
    // A refused value is refused at once, the scenario unchanged, nothing pending.
    let old = app.scenario.clone();
    app.scenario.control.zone_mm = -1.0;
    assert!(!app.apply_edit(old.clone(), false));
    assert_eq!(app.scenario, old);
    assert!(app.status.is_error() && !app.sim_pending());
    // The synchronous path still waits for its answer.
    app.scenario.control.zone_mm += 0.5;
    assert!(app.resimulate());
    assert!(!app.sim_pending());
}

/// Issue 22: the Help menu lists the keys and gestures (the same table as the guide's workbench
/// page) and offers the guide's page, whose file exists.
#[test]
fn the_help_menu_lists_the_keys_and_the_guide_has_the_same_table() {
    let mut h = harness(App::paper());
    h.run();
    h.get_by_label("Help").click();
    h.run();
    h.get_by_label("Keys and gestures");
    h.get_by_label("Open the guide's workbench page");
    for (key, _, what) in halfstep::workbench::ui::KEYS {
        assert!(
            h.query_all_by_label(key).next().is_some(),
            "{key} not listed"
        );
        assert!(
            h.query_all_by_label(what).next().is_some(),
            "{what} not listed"
        );
    }
    let page = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/guide/workbench.md"
    ))
    .unwrap();
    for (key, place, what) in halfstep::workbench::ui::KEYS {
        let row = format!("| {key} | {place} | {what} |");
        assert!(
            page.contains(&row),
            "the guide's workbench page lacks the row {row}"
        );
    }
}

/// Issue 23: File → Open on a robot's scenario (Talos from example-robot-data, the folder
/// `HALFSTEP_ROBOTS_DIR` names; skipped without it unless `HALFSTEP_REQUIRE_ROBOTS=1`) simulates
/// the robot and the tables show its own joint numbers.
#[test]
fn a_robot_scenario_opens_and_simulates() {
    let Some(dir) = std::env::var_os("HALFSTEP_ROBOTS_DIR") else {
        assert!(
            std::env::var("HALFSTEP_REQUIRE_ROBOTS").as_deref() != Ok("1"),
            "HALFSTEP_ROBOTS_DIR is not set (HALFSTEP_REQUIRE_ROBOTS=1)"
        );
        eprintln!("SKIPPED: set HALFSTEP_ROBOTS_DIR (see tests/robots.rs)");
        return;
    };
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    // A copy that finds the robot through its own package path (no process environment).
    let text = std::fs::read_to_string(root.join("scenarios/talos-pid.toml")).unwrap();
    let map = root.join("assets/robots/talos.toml");
    let text = text.replace(
        "\"../assets/robots/talos.toml\"",
        &format!(
            "{:?}\npackage_path = [{:?}]",
            map.display().to_string(),
            dir
        ),
    );
    let tmp = std::env::temp_dir().join(format!("halfstep-ui-robot-{}.toml", std::process::id()));
    std::fs::write(&tmp, text).unwrap();
    let mut h = harness(App::paper());
    let opened = h.state_mut().open(&tmp);
    assert!(opened, "{:?}", h.state().status);
    h.run();
    let app = h.state();
    assert_eq!(app.scenario.name, "talos-pid");
    assert!(app.len() > 300, "{} samples", app.len());
    assert!(app.other.is_some(), "both regulators simulated");
    h.get_by_label("Table 1 kp 5,7 max");
    std::fs::remove_file(&tmp).ok();
}
