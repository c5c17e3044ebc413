//! The workbench read by a person at 1280×800 (issue 13), driven headless with egui_kittest:
//! every plot has a title and lies whole in the window once scrolled to (one column at
//! 1280×800, two when wider), the time plots pan together and a double click resets them, and
//! the fuzzy editor's transfer surface is never cut off.
#![cfg(feature = "gui")]

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use halfstep::workbench::{App, ui};

/// Presses at `from`, moves in steps to `to` and releases.
fn drag(h: &mut Harness<'static, App>, from: egui::Pos2, to: egui::Pos2) {
    h.event(egui::Event::PointerMoved(from));
    h.run();
    for (pos, pressed) in [(from, true), (to, false)] {
        if !pressed {
            for k in 1..=5 {
                h.event(egui::Event::PointerMoved(
                    from + (to - from) * (k as f32 / 5.0),
                ));
                h.run();
            }
        }
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
        h.run();
    }
}

/// A harness the size of a 1280×800 screen (or another), opened on `tab`, its frames 1/60 s
/// apart (as a screen's: two clicks make a double click).
fn harness_sized(app: App, tab: halfstep::workbench::Tab, w: f32, h: f32) -> Harness<'static, App> {
    let mut app = app;
    app.tab = tab;
    let mut h = Harness::builder()
        .with_size(egui::vec2(w, h))
        .with_step_dt(1.0 / 60.0)
        .build_ui_state(|ui, app: &mut App| ui::run_frame(ui, app), app);
    h.run();
    h
}

/// The part of the window the central tab may use: right of the scenario panel (from the first
/// tab button), left of the metrics panel, above the time panel.
fn central_area(h: &Harness<'static, App>) -> egui::Rect {
    let left = h.get_by_label("3D view").rect().min.x;
    let right = h.get_by_label("Outcome").rect().min.x;
    let bottom = h.get_by_label("Run from start").rect().min.y;
    let top = h.get_by_label("Plots").rect().max.y;
    egui::Rect::from_min_max(egui::pos2(left, top), egui::pos2(right, bottom))
}

#[test]
fn every_plot_has_a_title_and_is_shown_whole_at_1280x800_and_wider() {
    use halfstep::workbench::panels::plots::PLOT_LABEL_SUFFIX;
    for (w, hh) in [(1280.0, 800.0), (1920.0, 1080.0)] {
        let mut h = harness_sized(App::paper(), halfstep::workbench::Tab::Plots, w, hh);
        let area = central_area(&h);
        let plots: Vec<String> = h
            .query_all_by_label_contains(PLOT_LABEL_SUFFIX)
            .filter_map(|n| n.accesskit_node().label())
            .collect();
        // ZMP x/y, ZMP and ξ x/y, joint errors, Δu, three gain plots, margin, ZMP path.
        assert_eq!(plots.len(), 11, "{plots:?}");
        // Reflow: two columns where there is room, one at 1280×800.
        let tops: Vec<f32> = plots[..2]
            .iter()
            .map(|l| h.get_by_label(l).rect().min.y)
            .collect();
        let wide = area.width() > 1000.0;
        assert_eq!(
            tops[0] == tops[1],
            wide,
            "{w}x{hh}: tops {tops:?}, area {area:?}"
        );
        for label in &plots {
            let title = label.strip_suffix(PLOT_LABEL_SUFFIX).unwrap();
            h.get_by_label(label).scroll_to_me();
            h.run();
            let (p, t) = (h.get_by_label(label).rect(), h.get_by_label(title).rect());
            // The plot lies whole in the central area once scrolled to, its title just above it.
            let inside = |r: egui::Rect| area.expand(1.0).contains_rect(r);
            assert!(inside(p), "{w}x{hh}: {label} at {p:?}, area {area:?}");
            assert!(inside(t), "{w}x{hh}: title {title} at {t:?}");
            assert!(
                t.max.y <= p.min.y && p.min.y - t.max.y < 60.0,
                "{title}: {t:?} {p:?}"
            );
            assert!(p.height() > 150.0 && p.width() > 300.0, "{label}: {p:?}");
        }
    }
}

#[test]
fn time_plots_pan_together_and_a_double_click_resets_them() {
    use halfstep::workbench::panels::plots::{PLOT_LABEL_SUFFIX, plot_id};
    let mut h = harness_sized(App::paper(), halfstep::workbench::Tab::Plots, 1280.0, 800.0);
    let labels: Vec<String> = h
        .query_all_by_label_contains(PLOT_LABEL_SUFFIX)
        .filter_map(|n| n.accesskit_node().label())
        .collect();
    let title = |l: &String| l.strip_suffix(PLOT_LABEL_SUFFIX).unwrap().to_string();
    let (first, second) = (title(&labels[0]), title(&labels[1]));
    let x_range = |h: &Harness<'static, App>, t: &str| {
        let m = egui_plot::PlotMemory::load(&h.ctx, plot_id(t)).expect("plot memory");
        let b = *m.bounds();
        (b.min()[0], b.max()[0])
    };
    let start = x_range(&h, &first);
    assert!(
        start.0 <= 0.0 && start.1 >= 390.0,
        "the whole half-step, ms: {start:?}"
    );
    assert_eq!(x_range(&h, &second), start, "one time axis");
    // Drag the first plot left by 150 px: both plots show later times.
    let r = h.get_by_label(&labels[0]).rect();
    drag(&mut h, r.center(), r.center() - egui::vec2(150.0, 0.0));
    let panned = x_range(&h, &first);
    assert!(panned.0 > start.0 + 50.0, "{start:?} -> {panned:?}");
    let other = x_range(&h, &second);
    assert!((other.0 - panned.0).abs() < 1e-6 && (other.1 - panned.1).abs() < 1e-6);
    // A double click resets the view (of the linked plots too).
    h.get_by_label(&labels[0]).hover();
    h.run();
    // Two clicks (each event is a frame of 1/60 s): a double click.
    h.get_by_label(&labels[0]).click();
    h.get_by_label(&labels[0]).click();
    h.run();
    for t in [&first, &second] {
        let back = x_range(&h, t);
        assert!(
            (back.0 - start.0).abs() < 1.0 && (back.1 - start.1).abs() < 1.0,
            "{t}: {start:?} -> {back:?}"
        );
    }
}

#[test]
fn the_fuzzy_transfer_surface_is_shown_whole_at_1280x800_and_side_by_side() {
    let mut sc = halfstep::scenario::Scenario::paper();
    sc.control.local = halfstep::scenario::LocalKind::Fuzzy;
    for (w, hh) in [(1280.0, 800.0), (1700.0, 600.0)] {
        let mut h = harness_sized(App::new(sc.clone()), halfstep::workbench::Tab::Fuzzy, w, hh);
        let area = central_area(&h);
        // The surface lies between its title and its caption (the colour scale's range).
        h.get_by_label_contains("output from").scroll_to_me();
        h.run();
        let title = h.get_by_label_contains("Transfer surface").rect();
        let caption = h.get_by_label_contains("output from").rect();
        assert!(
            caption.min.y - title.max.y > 150.0,
            "the surface is between them"
        );
        for r in [title, caption] {
            assert!(
                area.expand(1.0).contains_rect(r),
                "{w}x{hh}: {r:?} in {area:?}"
            );
        }
    }
}

/// Issue 22: at 1280×800 the metrics panel's four-controller table shows all four columns and
/// whole outcome cells without scrolling sideways: every column heading and every outcome cell
/// lies inside the panel (right of its left edge, left of the window's).
#[test]
fn the_four_controllers_table_shows_every_column_whole_at_1280x800() {
    let (w, hh) = (1280.0, 800.0);
    let mut h = harness_sized(App::paper(), halfstep::workbench::Tab::View3d, w, hh);
    h.run();
    let panel_left = h.get_by_label("Outcome").rect().min.x;
    let table_top = h.get_by_label("Four controllers").rect().max.y;
    let inside =
        |r: egui::Rect| r.min.x >= panel_left - 1.0 && r.max.x <= w + 0.5 && r.min.y > table_top;
    for name in ["baseline", "ZMP only", "PID", "fuzzy"] {
        let found: Vec<egui::Rect> = h
            .query_all_by_label(name)
            .map(|n| n.rect())
            .filter(|r| r.min.y > table_top)
            .collect();
        assert!(!found.is_empty(), "no column heading {name:?}");
        assert!(
            found.iter().all(|r| inside(*r)),
            "{name:?} cut off: {found:?} (panel from x = {panel_left})"
        );
    }
    // The outcome row: each controller's first clause, whole.
    let outcomes: Vec<String> = {
        let app = h.state_mut();
        let mut v: Vec<String> = match app.ablation().cloned() {
            Some(a) => a
                .iter()
                .map(|m| m.as_ref().map(|m| m.outcome.clone()).unwrap())
                .collect(),
            None => panic!("the ablation ran"),
        };
        v.push(app.run.as_ref().unwrap().outcome());
        v.push(app.other.as_ref().unwrap().outcome());
        v
    };
    let row = h.get_by_label("outcome").rect();
    for o in &outcomes {
        let short = o.split(';').next().unwrap().trim();
        let cells: Vec<egui::Rect> = h
            .query_all_by_label(short)
            .map(|n| n.rect())
            .filter(|r| r.min.y >= row.min.y - 1.0 && r.min.y <= row.max.y + 1.0)
            .collect();
        assert!(
            !cells.is_empty(),
            "no outcome cell {short:?} in the row at y = {}",
            row.min.y
        );
        assert!(
            cells.iter().all(|r| inside(*r)),
            "{short:?} cut off: {cells:?}"
        );
    }
}
