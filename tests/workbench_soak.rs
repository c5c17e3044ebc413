//! A soak test of the workbench (issue 21, item 3): thousands of random but valid UI actions
//! from a fixed seed over every panel, headless (egui_kittest), driven by label as a user
//! would: scenario edits (zone, perturbation, Tables 1–2, fuzzy scales, body and timing),
//! membership-function drags and parameter edits, rule-grid choices, sets added and removed,
//! undo/redo (keys and the Edit menu), tab switches, every file dialog cancelled (no dialog and
//! no typed path), the quit dialog cancelled, play/step/scrub/range, A/B and fork choices, plot
//! clicks and 3D view presets.
//!
//! Asserted: no panic; after every action the scenario validates, the cursor and the range are
//! inside the run, a run exists, a cancelled dialog changed nothing; at the end of every epoch
//! (150 actions) undoing everything gives back the starting scenario's `Scenario::hash`, and
//! every fourth epoch redoing everything gives back the epoch's newest one; the undo history is
//! bounded (200 steps: pushed past it at the end, the oldest are dropped); egui's memory and the
//! process's RSS stay within stated bounds.
//!
//! Cost: every edit re-simulates both regulators and the metrics panel then simulates the
//! ablation's two other runs (4 half-steps of the paper scenario per edit), so edits are about a
//! third of the actions and body/timing edits (a new reference) rarer still; the scenario is
//! the paper's (PID, perturbed) with `timing.sample_s` = 4 ms: 103 samples instead of 410, 18 ms
//! for an edit's four runs instead of 71 ms, measured at load ≈ 8 (balance is still kept by both
//! regulators). Set `HALFSTEP_SOAK_ACTIONS` (default 2000) for a longer run,
//! `HALFSTEP_SOAK_SEED` (default 21) for another seed; a failure names the seed, and a broken
//! invariant the last 12 actions.
#![cfg(feature = "gui")]

use adapter::Bench;
use egui::accesskit::Role;
use egui_kittest::kittest::{NodeT, Queryable};

/// Every call into the workbench's `App` lives here, so that a change of its API (re-simulation
/// off the UI thread) is adapted in one place. `frame` is where results are waited for.
mod adapter {
    use egui_kittest::Harness;
    use halfstep::scenario::Scenario;
    use halfstep::workbench::{App, Status, ui};

    /// The workbench in a headless harness.
    pub struct Bench {
        /// The harness (its queries find the widgets by label).
        pub h: Harness<'static, App>,
        /// Frames that did not settle within kittest's step limit (a UI repainting forever).
        pub unsettled: usize,
        /// Frames run.
        pub frames: u64,
    }

    impl Bench {
        /// A workbench on `sc`, simulated, that never opens a file dialog.
        pub fn new(sc: Scenario) -> Bench {
            let mut app = App::new(sc);
            app.no_dialog = true;
            app.config_dir = None;
            let h = Harness::builder()
                .with_size(egui::vec2(1600.0, 1400.0))
                .build_ui_state(|ui, app: &mut App| ui::run_frame(ui, app), app);
            let mut b = Bench {
                h,
                unsettled: 0,
                frames: 0,
            };
            b.frame();
            b
        }

        /// Runs frames until the UI settles, then waits for what the App computes (today
        /// re-simulation is synchronous: nothing to wait for).
        pub fn frame(&mut self) {
            match self.h.run_ok() {
                Some(n) => self.frames += n,
                None => self.unsettled += 1,
            }
        }

        /// Advances playback by `dt_s` of wall time (what the window does between frames).
        pub fn tick(&mut self, dt_s: f64) {
            self.h.state_mut().tick(dt_s);
        }

        /// The scenario's hash.
        pub fn hash(&self) -> String {
            self.h.state().scenario.hash()
        }

        /// Undo steps available.
        pub fn can_undo(&self) -> bool {
            self.h.state().can_undo()
        }

        /// Redo steps available.
        pub fn can_redo(&self) -> bool {
            self.h.state().can_redo()
        }

        /// Ctrl+Z, then a frame.
        pub fn undo_key(&mut self) {
            self.h
                .key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
            self.frame();
        }

        /// Ctrl+Shift+Z, then a frame.
        pub fn redo_key(&mut self) {
            self.h.key_press_modifiers(
                egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
                egui::Key::Z,
            );
            self.frame();
        }

        /// The status line's text and whether it is an error.
        pub fn status(&self) -> (String, bool) {
            let s = &self.h.state().status;
            (s.text().to_string(), matches!(s, Status::Error(_)))
        }

        /// The quit dialog is open.
        pub fn confirm_quit(&self) -> bool {
            self.h.state().confirm_quit
        }

        /// A quit was accepted.
        pub fn quit(&self) -> bool {
            self.h.state().quit
        }

        /// The output sets of the fuzzy system in use (the rule grid's choices).
        pub fn output_sets(&self) -> Vec<String> {
            let f = self.h.state().fis().expect("the fuzzy system");
            f.outputs[0].mfs.iter().map(|m| m.name.clone()).collect()
        }

        /// Sets of the fuzzy variable the editor shows.
        pub fn shown_sets(&self) -> usize {
            let a = self.h.state();
            let f = a.fis().expect("the fuzzy system");
            let k = a.fuzzy_var;
            let v = if k < f.inputs.len() {
                &f.inputs[k]
            } else {
                &f.outputs[k - f.inputs.len()]
            };
            v.mfs.len()
        }

        /// The central tab's title.
        pub fn tab(&self) -> &'static str {
            self.h.state().tab.label()
        }

        /// Half-steps walked.
        pub fn steps(&self) -> usize {
            self.h.state().scenario.timing.steps
        }

        /// Checks what must hold after any action; Err says what does not.
        pub fn invariants(&self) -> Result<(), String> {
            let a = self.h.state();
            a.scenario
                .validate()
                .map_err(|e| format!("the App holds an invalid scenario: {e}"))?;
            let n = a.len();
            if a.run.is_none() || n == 0 {
                return Err("no run".into());
            }
            if a.cursor >= n {
                return Err(format!("cursor {} of {n} samples", a.cursor));
            }
            if a.range.0 >= n || a.range.1 >= n {
                return Err(format!("range {:?} of {n} samples", a.range));
            }
            Ok(())
        }

        /// Entries in egui's memory (widget state kept between frames).
        pub fn egui_memory_entries(&self) -> usize {
            self.h.ctx.memory(|m| m.data.len())
        }
    }
}

/// A tiny PRNG (splitmix64): a fixed seed gives the same actions on every machine.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in 0..n (n > 0).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    /// Uniform in [a, b).
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn chance(&mut self, p: f64) -> bool {
        self.range(0.0, 1.0) < p
    }
    fn pick<'a, T>(&mut self, xs: &'a [T]) -> Option<&'a T> {
        (!xs.is_empty()).then(|| &xs[self.below(xs.len())])
    }
}

/// The process's resident set, bytes (/proc/self/statm; None where there is none).
fn rss_bytes() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = s.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4096)
}

/// The labels of the widgets whose label contains `part` and that have role `role` (any role
/// when None), in tree order.
fn labels(b: &Bench, part: &str, role: Option<Role>) -> Vec<String> {
    b.h.query_all_by_label_contains(part)
        .filter(|n| role.is_none_or(|r| n.accesskit_node().role() == r))
        .filter_map(|n| n.accesskit_node().label())
        .collect()
}

/// Clicks the one widget labelled exactly `label` (with `role` when given); false when there is
/// none or several.
fn click(b: &mut Bench, label: &str, role: Option<Role>) -> bool {
    let found = match role {
        Some(r) => {
            let mut all = b.h.query_all_by_role_and_label(r, label);
            match (all.next(), all.next()) {
                (Some(n), None) => {
                    n.click();
                    true
                }
                _ => false,
            }
        }
        None => {
            let mut all = b.h.query_all_by_label(label);
            match (all.next(), all.next()) {
                (Some(n), None) => {
                    n.click();
                    true
                }
                _ => false,
            }
        }
    };
    if found {
        b.frame();
    }
    found
}

/// Sets the numeric field labelled `label` to what `f` makes of its value (skipped when the
/// field is not shown).
fn set_field(b: &mut Bench, label: &str, f: impl FnOnce(f64) -> f64) -> bool {
    let v = match b.h.query_by_label(label) {
        Some(n) => {
            let v = f(n.accesskit_node().numeric_value().unwrap_or(0.0));
            n.set_value_accesskit(v);
            true
        }
        None => false,
    };
    if v {
        b.frame();
    }
    v
}

/// Presses at `from`, moves in steps to `to` and releases, with `modifiers` held.
fn drag(b: &mut Bench, from: egui::Pos2, to: egui::Pos2, modifiers: egui::Modifiers) {
    let h = &mut b.h;
    h.event(egui::Event::ModifiersChanged(modifiers));
    h.event(egui::Event::PointerMoved(from));
    b.frame();
    b.h.event(egui::Event::PointerButton {
        pos: from,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers,
    });
    b.frame();
    for k in 1..=4 {
        let p = from + (to - from) * (k as f32 / 4.0);
        b.h.event(egui::Event::PointerMoved(p));
        b.frame();
    }
    b.h.event(egui::Event::PointerButton {
        pos: to,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers,
    });
    b.frame();
    b.h.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    b.frame();
}

/// A value near `v`: scaled by 0.5–1.5, or nudged, or (rarely) anything in ±2|v|+1.
fn near(rng: &mut Rng, v: f64) -> f64 {
    match rng.below(10) {
        0 => rng.range(-2.0 * v.abs() - 1.0, 2.0 * v.abs() + 1.0),
        1..=5 => v * rng.range(0.5, 1.5),
        _ => v + rng.range(-0.1, 0.1) * v.abs().max(1e-3),
    }
}

/// Opens a collapsing header of the scenario panel when it is closed (its fields then exist).
fn open_header(b: &mut Bench, header: &str, probe: &str) {
    if labels(b, probe, None).is_empty() {
        click(b, header, None);
    }
}

const FILE_ITEMS: [&str; 9] = [
    "Open scenario...",
    "Save as...",
    "Save",
    "Export CSV (every sample)...",
    "Export CSV of the selected range...",
    "Import .fis/.fll...",
    "Export .fis/.fll...",
    "Screenshot of the 3D view...",
    "Export animation of the selected range...",
];

/// One random action; returns its name (for the failure message). Edits are about a third.
fn action(b: &mut Bench, rng: &mut Rng) -> String {
    let k = rng.below(100);
    match k {
        // --- scenario edits (re-simulate) ---
        0..=4 => {
            set_field(b, "zone half-width mm", |v| near(rng, v));
            "zone".into()
        }
        5..=11 => {
            let l = labels(b, "Table 1 ", None);
            if let Some(l) = rng.pick(&l).cloned() {
                set_field(b, &l, |v| near(rng, v));
                return format!("set {l}");
            }
            "table 1 (none)".into()
        }
        12..=13 => {
            open_header(b, "Table 2: local PID (Δu per rad)", "Table 2 ");
            let l = labels(b, "Table 2 ", None);
            if let Some(l) = rng.pick(&l).cloned() {
                set_field(b, &l, |v| near(rng, v));
                return format!("set {l}");
            }
            "table 2 (none)".into()
        }
        14..=16 => {
            let l = labels(b, "offset joint ", None);
            if let Some(l) = rng.pick(&l).cloned() {
                set_field(b, &l, |_| rng.range(-8.0, 8.0));
                return format!("set {l}");
            }
            "offset (none)".into()
        }
        17 => {
            // Add an offset at a random joint, or remove one ("x" buttons: remove).
            if rng.chance(0.5) && labels(b, "offset joint ", None).len() < 6 {
                set_field(b, "joint ", |_| (1 + rng.below(54)) as f64);
                click(b, "add offset", None);
                "add offset".into()
            } else {
                if labels(b, "offset joint ", None).len() > 1 {
                    // The perturbation's remove buttons (the fuzzy editor's are "remove set …").
                    let all: Vec<_> = b.h.query_all_by_role_and_label(Role::Button, "x").collect();
                    if let Some(x) = rng.pick(&all) {
                        x.click();
                        b.frame();
                    }
                }
                "remove offset".into()
            }
        }
        18..=19 => {
            let r = if rng.chance(0.5) { "PID" } else { "Fuzzy" };
            click(b, r, Some(Role::RadioButton));
            format!("regulator {r}")
        }
        20..=21 => {
            open_header(b, "Fuzzy: k_fuzzy schedule and scales", "error scale");
            let mut l = labels(b, "kf ", None);
            l.extend(
                [
                    "error scale /rad",
                    "error-change scale /rad",
                    "output scale factor",
                ]
                .map(String::from),
            );
            let l = rng.pick(&l).cloned().unwrap_or_default();
            set_field(b, &l, |v| near(rng, v));
            format!("set {l}")
        }
        22 => {
            // Body and timing: a new reference (slower); a walk of at most 2 half-steps.
            open_header(b, "Body and timing", "mass kg");
            let (l, v) = match rng.below(6) {
                0 => ("mass kg", rng.range(60.0, 90.0)),
                1 => ("height m", rng.range(1.6, 1.9)),
                2 => ("duration s", rng.range(0.45, 0.55)),
                3 => ("sample time ms", rng.range(3.0, 6.0)),
                4 => ("half-steps to walk", if b.steps() == 1 { 2.0 } else { 1.0 }),
                _ => ("end at the swing foot's touch-down", f64::NAN),
            };
            if v.is_nan() {
                click(b, l, None);
            } else {
                set_field(b, l, |_| v);
            }
            format!("body/timing {l} = {v}")
        }
        // --- the fuzzy editor (edits: set_fis) ---
        23..=26 => fuzzy_action(b, rng),
        // --- undo / redo ---
        27..=30 => {
            b.undo_key();
            "undo".into()
        }
        31..=32 => {
            b.redo_key();
            "redo".into()
        }
        33 => {
            click(b, "Edit", None);
            let item = if rng.chance(0.5) {
                "Undo (Ctrl+Z)"
            } else {
                "Redo (Ctrl+Shift+Z)"
            };
            click(b, item, None);
            b.h.key_press(egui::Key::Escape);
            b.frame();
            format!("menu {item}")
        }
        // --- tabs ---
        34..=43 => {
            let t = ["3D view", "Plots", "Fuzzy editor"][rng.below(3)];
            click(b, t, None);
            format!("tab {t}")
        }
        // --- file dialogs, cancelled (no dialog, no typed path): nothing changes ---
        44..=47 => {
            let before = b.hash();
            let item = FILE_ITEMS[rng.below(FILE_ITEMS.len())];
            click(b, "File", None);
            let clicked = click(b, item, None);
            b.h.key_press(egui::Key::Escape);
            b.frame();
            assert_eq!(b.hash(), before, "{item}: the scenario changed");
            if clicked {
                let (text, error) = b.status();
                assert!(
                    error && text.contains("type a path"),
                    "{item}: status {text:?}"
                );
            }
            format!("file {item} cancelled")
        }
        48 => {
            click(b, "File", None);
            click(b, "Quit", None);
            if b.confirm_quit() {
                click(b, "Cancel", None);
            }
            assert!(!b.confirm_quit() && !b.quit(), "quit cancelled");
            b.h.key_press(egui::Key::Escape);
            b.frame();
            "quit cancelled".into()
        }
        // --- time: play, step, scrub, range ---
        49..=55 => {
            set_field(b, "time", |v| (v + rng.range(-200.0, 200.0)).max(0.0));
            "scrub".into()
        }
        56..=61 => {
            let key = [
                egui::Key::ArrowLeft,
                egui::Key::ArrowRight,
                egui::Key::Home,
                egui::Key::End,
                egui::Key::Space,
            ][rng.below(5)];
            b.h.key_press(key);
            b.frame();
            format!("key {key:?}")
        }
        62..=67 => {
            let l = [
                "Run from start",
                "Run to cursor",
                "Step",
                "Play",
                "Pause",
                "loop",
            ][rng.below(6)];
            click(b, l, None);
            // What the window does while playing: ticks between frames.
            for _ in 0..rng.below(6) {
                b.tick(rng.range(0.0, 0.08));
                b.frame();
            }
            format!("time {l}")
        }
        68..=70 => {
            let l = match rng.below(5) {
                0 => "range from ms",
                1 => "range to ms",
                2 => "from cursor",
                3 => "to cursor",
                _ => "all",
            };
            if l.ends_with("ms") {
                set_field(b, l, |v| (v + rng.range(-100.0, 100.0)).max(0.0));
            } else {
                click(b, l, None);
            }
            format!("range {l}")
        }
        // --- metrics panel: A/B and fork ---
        71..=74 => {
            let l = match rng.below(7) {
                0 => "show the previous run (A/B)",
                1 => "keep it (edits no longer replace it)",
                2 => "sticks",
                3 => "ghost",
                4 => "hidden",
                5 => "Apply from here",
                _ => "edits apply from t = 0 again",
            };
            click(b, l, None);
            format!("metrics {l}")
        }
        // --- plots and 3D view ---
        75..=79 => {
            if b.tab() != "Plots" {
                click(b, "Plots", None);
            }
            let plots = labels(
                b,
                halfstep::workbench::panels::plots::PLOT_LABEL_SUFFIX,
                None,
            );
            if let Some(p) = rng.pick(&plots).cloned() {
                let Some(r) = b.h.query_all_by_label(&p).next().map(|n| n.rect()) else {
                    return "plots (gone)".into();
                };
                let at = egui::pos2(
                    r.left() + rng.range(0.05, 0.95) as f32 * r.width(),
                    r.top() + rng.range(0.05, 0.95) as f32 * r.height(),
                );
                if r.height() > 4.0 && at.y < 1390.0 {
                    b.h.event(egui::Event::PointerMoved(at));
                    b.frame();
                    b.h.event(egui::Event::PointerButton {
                        pos: at,
                        button: egui::PointerButton::Primary,
                        pressed: true,
                        modifiers: egui::Modifiers::NONE,
                    });
                    b.h.event(egui::Event::PointerButton {
                        pos: at,
                        button: egui::PointerButton::Primary,
                        pressed: false,
                        modifiers: egui::Modifiers::NONE,
                    });
                    b.frame();
                }
                return format!("click plot {p}");
            }
            "plots (none)".into()
        }
        80..=84 => {
            if b.tab() != "3D view" {
                click(b, "3D view", None);
            }
            let v = ["perspective", "sagittal", "frontal", "top"][rng.below(4)];
            click(b, v, Some(Role::Button));
            format!("view {v}")
        }
        // --- scroll the side panels, hover around ---
        _ => {
            let at = egui::pos2(rng.range(0.0, 1600.0) as f32, rng.range(0.0, 1400.0) as f32);
            b.h.event(egui::Event::PointerMoved(at));
            if rng.chance(0.5) {
                b.h.event(egui::Event::MouseWheel {
                    unit: egui::MouseWheelUnit::Point,
                    delta: egui::vec2(0.0, rng.range(-300.0, 300.0) as f32),
                    phase: egui::TouchPhase::Move,
                    source: egui::MouseWheelSource::Wheel,
                    modifiers: egui::Modifiers::NONE,
                });
            }
            b.frame();
            "hover/scroll".into()
        }
    }
}

/// An action of the fuzzy editor: a membership function dragged (moved or widened), a
/// parameter typed, a rule's output chosen, a variable chosen, a set added or removed, a
/// regulated joint's firing chosen.
fn fuzzy_action(b: &mut Bench, rng: &mut Rng) -> String {
    if b.tab() != "Fuzzy editor" {
        click(b, "Fuzzy editor", None);
    }
    match rng.below(7) {
        0 | 1 => {
            let Some(r) =
                b.h.query_by_label("membership functions plot")
                    .map(|n| n.rect())
            else {
                return "mf drag (no plot)".into();
            };
            let at = egui::pos2(
                r.left() + rng.range(0.1, 0.9) as f32 * r.width(),
                r.top() + rng.range(0.1, 0.5) as f32 * r.height(),
            );
            let to = at + egui::vec2(rng.range(-80.0, 80.0) as f32, 0.0);
            let m = if rng.chance(0.3) {
                egui::Modifiers::SHIFT
            } else {
                egui::Modifiers::NONE
            };
            drag(b, at, to, m);
            "mf drag".into()
        }
        2 => {
            let l = labels(b, " param ", None);
            if let Some(l) = rng.pick(&l).cloned() {
                set_field(b, &l, |v| near(rng, v));
                return format!("set {l}");
            }
            "mf param (none)".into()
        }
        3 => {
            let rules = labels(b, "rule ", Some(Role::ComboBox));
            let Some(rule) = rng.pick(&rules).cloned() else {
                return "rule (none)".into();
            };
            let mut outs = b.output_sets();
            outs.push("-".into());
            let choice = rng.pick(&outs).cloned().unwrap_or_default();
            if click(b, &rule, Some(Role::ComboBox)) {
                // The popup's option; when ambiguous or absent, the popup is closed.
                if !click(b, &choice, Some(Role::Button)) {
                    b.h.key_press(egui::Key::Escape);
                    b.frame();
                }
            }
            format!("{rule} -> {choice}")
        }
        4 => {
            let mut vars = labels(b, "input: ", None);
            vars.extend(labels(b, "output: ", None));
            let v = rng.pick(&vars).cloned().unwrap_or_default();
            click(b, &v, None);
            format!("variable {v}")
        }
        5 => {
            let n = b.shown_sets();
            if n < 7 && (n <= 3 || rng.chance(0.5)) {
                click(b, "add set", None);
                "add set".into()
            } else {
                let l = labels(b, "remove set ", None);
                let l = rng.pick(&l).cloned().unwrap_or_default();
                click(b, &l, None);
                l
            }
        }
        _ => {
            let l = labels(b, "firing joint ", None);
            let l = rng.pick(&l).cloned().unwrap_or_default();
            click(b, &l, None);
            l
        }
    }
}

/// Undoes everything with Ctrl+Z; returns the steps taken.
fn undo_all(b: &mut Bench) -> usize {
    let mut n = 0;
    while b.can_undo() {
        b.undo_key();
        n += 1;
        assert!(n <= 200, "more than 200 undo steps");
    }
    n
}

/// Redoes everything with Ctrl+Shift+Z; returns the steps taken.
fn redo_all(b: &mut Bench) -> usize {
    let mut n = 0;
    while b.can_redo() {
        b.redo_key();
        n += 1;
        assert!(n <= 200, "more than 200 redo steps");
    }
    n
}

fn env_usize(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[test]
fn thousands_of_random_actions_over_every_panel() {
    let actions = env_usize("HALFSTEP_SOAK_ACTIONS", 2000) as usize;
    let seed = env_usize("HALFSTEP_SOAK_SEED", 21);
    let epoch = 150;
    let mut sc = halfstep::scenario::Scenario::paper();
    sc.timing.sample_s = 0.004;
    let mut b = Bench::new(sc);
    let start = b.hash();
    let mut rng = Rng(seed);
    let t0 = std::time::Instant::now();
    let mut last: Vec<String> = Vec::new();
    let (mut rss_warm, mut mem_warm) = (None, 0);
    let mut undone_max = 0;
    for i in 0..actions {
        let what = action(&mut b, &mut rng);
        last.push(format!("{i}: {what}"));
        if last.len() > 12 {
            last.remove(0);
        }
        if let Err(e) = b.invariants() {
            panic!(
                "seed {seed}, action {i} ({what}): {e}; the last actions:\n{}",
                last.join("\n")
            );
        }
        if (i + 1) % epoch == 0 || i + 1 == actions {
            // Redo what the epoch's undos left (to the newest edit), then undo everything: back
            // to the start (an epoch has fewer than 200 edits, so none was dropped); every
            // fourth epoch, redo everything (back to the newest) and undo again.
            redo_all(&mut b);
            let here = b.hash();
            let n = undo_all(&mut b);
            undone_max = undone_max.max(n);
            assert_eq!(
                b.hash(),
                start,
                "seed {seed}: after action {i}, {n} undos did not give back the start"
            );
            if (i + 1) / epoch % 4 == 1 {
                let redone = redo_all(&mut b);
                assert_eq!(redone, n, "seed {seed}: every undo step redone");
                assert_eq!(
                    b.hash(),
                    here,
                    "seed {seed}: redoing everything after action {i}"
                );
                assert_eq!(undo_all(&mut b), n);
                assert_eq!(b.hash(), start);
            }
            if rss_warm.is_none() {
                rss_warm = rss_bytes();
                mem_warm = b.egui_memory_entries();
            }
        }
    }
    let soak_s = t0.elapsed().as_secs_f64();

    // The undo history is bounded: 210 distinct edits keep the last 200.
    click(&mut b, "3D view", None);
    let zone0 =
        b.h.get_by_label("zone half-width mm")
            .accesskit_node()
            .numeric_value();
    for k in 0..210 {
        set_field(&mut b, "zone half-width mm", |_| 20.0 + 0.25 * k as f64);
    }
    let after = b.hash();
    let n = undo_all(&mut b);
    assert_eq!(n, 200, "the undo history keeps 200 steps");
    assert_ne!(b.hash(), start, "the oldest steps were dropped");
    let zone =
        b.h.get_by_label("zone half-width mm")
            .accesskit_node()
            .numeric_value();
    assert_eq!(
        zone,
        Some(20.0 + 0.25 * 9.0),
        "the 200 kept are the last ones (from {zone0:?})"
    );
    b.redo_key();
    assert_ne!(b.hash(), after, "one redo of 200");

    let rss_end = rss_bytes();
    let mem_end = b.egui_memory_entries();
    eprintln!(
        "soak: seed {seed}, {actions} actions in {soak_s:.1} s ({:.1} ms each), undo max {undone_max}, \
         egui memory {mem_warm} -> {mem_end} entries, RSS {:?} -> {:?} MiB, {} frames, unsettled {}; \
         whole test {:.1} s",
        1e3 * soak_s / actions as f64,
        rss_warm.map(|r| r >> 20),
        rss_end.map(|r| r >> 20),
        b.frames,
        b.unsettled,
        t0.elapsed().as_secs_f64()
    );
    // Memory bounded: egui keeps state per widget id seen, not per frame or per action.
    assert!(
        mem_end <= 2 * mem_warm + 200,
        "egui memory grew from {mem_warm} to {mem_end} entries"
    );
    // RSS after the first epoch (caches, undo history and ghosts filled) against the end
    // (measured: 20 MiB both): a leak of 32 KiB per action (a third of one 103-sample
    // recording) would pass 64 MiB over the default 2000 actions.
    if let (Some(w), Some(e)) = (rss_warm, rss_end) {
        assert!(
            e < w + (64 << 20),
            "RSS grew from {} to {} MiB",
            w >> 20,
            e >> 20
        );
    }
}
