//! The fuzzy editor tab: membership functions (draggable), the rule grid with the firing at the
//! cursor, the firing of every regulated joint, the transfer surface.

use super::{RED, fmt, legend};
use crate::fuzzy::Fis;
use crate::model::PAPER_NJ;
use crate::scenario::LocalKind;
use crate::sim::Recording;
use crate::workbench::{App, Status};
use egui::{Color32, RichText, Ui};
use egui_plot::{Line, Plot, VLine};

/// The fuzzy inputs at sample `i` for local joint `j` (paper number): scaled error and change.
fn fuzzy_inputs(app: &App, rec: &Recording, i: usize, j: usize) -> [f64; 2] {
    let f = &app.scenario.control.fuzzy;
    let e = |i: usize| rec.row(&rec.q_ref, i)[j - 1] - rec.row(&rec.q, i)[j - 1];
    crate::sim::fuzzy_inputs(
        [f.error_scale, f.error_change_scale],
        e(i),
        (i > 0).then(|| e(i - 1)),
    )
}

/// The fuzzy editor tab.
pub fn ui(ui: &mut Ui, app: &mut App) {
    // An imported system the regulator cannot use is shown (and editable here) without
    // being simulated.
    let viewing = app.fis_view.is_some();
    let fis = match app.fis_view.clone().map_or_else(|| app.fis(), Ok) {
        Ok(f) => f,
        Err(e) => {
            ui.colored_label(RED, format!("fuzzy system: {e}"));
            return;
        }
    };
    if viewing && view_notice(ui, &fis) {
        app.fis_view = None;
        return;
    }
    super::stale_note(ui, app);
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
        .filter(|j| (1..=app.model().map_or(PAPER_NJ, |m| m.nv())).contains(j))
        .collect();
    if app.fuzzy_joint >= joints.len() {
        app.fuzzy_joint = 0;
    }
    let mut firing: Vec<Firing> = Vec::new();
    if let (Some(r), Ok(mut ev)) = (fz_run, fis.compile())
        && fis.inputs.len() == 2
        && !viewing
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
        // Side by side, scrolled too: the transfer surface under the rule grid is never cut
        // off, whatever the window's height.
        egui::ScrollArea::vertical()
            .id_salt("fuzzy editor wide")
            .show(ui, |ui| {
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
            });
    }
    if viewing {
        if edited != fis {
            app.fis_view = Some(edited);
        }
    } else if edited != fis
        && app.set_fis(&edited, drag)
        && let Some(n) = note
    {
        app.status = Status::Info(format!("{n}; {}", app.status.text()));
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
    mf_plot(ui, fis, k, edited, drag, inputs);
    let values = var(fis, k)
        .mfs
        .iter()
        .filter(|m| m.kind.is_sugeno_output())
        .count();
    if values > 0 {
        ui.label(format!(
            "{values} term(s) of this variable are values (constant, linear, function), not \
             curves: not plotted, their parameters are below"
        ));
    }
    ui.small("drag a curve: move it · Shift+drag or right-drag: widen/narrow");
    ui.label(RichText::new("Membership functions (drag or type the parameters)").strong());
    let n_in = edited.inputs.len();
    ui.small(variable_units(k, n_in));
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
            let (kind, np) = (mf.kind, mf.params.len());
            for (pi, p) in mf.params.iter_mut().enumerate() {
                ui.label(kind.param_name(pi, np));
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
        ui.label(format!(
            "the rule grid and the transfer surface need two inputs and an output; this \
             system has {} and {}: its rules as a list",
            fis.inputs.len(),
            fis.outputs.len()
        ));
        rule_list(ui, fis, strengths);
    }
}

/// The notice above a viewed system: what it is and what the editor cannot show of it.
/// True when the user closes it.
fn view_notice(ui: &mut Ui, fis: &Fis) -> bool {
    let weighted = (0..fis.outputs.len())
        .filter(|&o| fis.output_is_weighted(o))
        .count();
    let mut cannot = vec!["not the regulator: not simulated".to_string()];
    if fis.inputs.len() != 2 {
        cannot.push("no rule grid or transfer surface (not two inputs)".into());
    }
    if weighted > 0 {
        cannot.push(format!(
            "{weighted} weighted (Sugeno/Tsukamoto) output(s): their terms are values, not curves"
        ));
    }
    let mut close = false;
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new(format!("Viewing '{}'", fis.name)).strong());
        ui.label(cannot.join("; "));
        close = ui.button("close").clicked();
    });
    close
}

/// Every rule as a line of text (`if x is A and y is not B then z is C (w)`), with its firing
/// strength at the cursor when known.
fn rule_list(ui: &mut Ui, fis: &Fis, strengths: &[f64]) {
    let prop = |v: &crate::fuzzy::Variable, k: i32, h: Option<&Vec<crate::fuzzy::Hedge>>| {
        let name = v
            .mfs
            .get(k.unsigned_abs() as usize - 1)
            .map_or("?", |m| m.name.as_str());
        let mut words: Vec<String> = h.into_iter().flatten().map(|h| h.word().into()).collect();
        if k < 0 {
            words.insert(0, "not".into());
        }
        words.retain(|w| !w.is_empty());
        words.push(name.into());
        format!("{} is {}", v.name, words.join(" "))
    };
    egui::ScrollArea::vertical()
        .id_salt("rule list")
        .max_height(420.0)
        .show(ui, |ui| {
            for (i, r) in fis.rules.iter().enumerate() {
                let join = match r.connective {
                    crate::fuzzy::Connective::And => " and ",
                    crate::fuzzy::Connective::Or => " or ",
                };
                let side = |idx: &[i32], vars: &[crate::fuzzy::Variable], hs: &[Vec<_>]| {
                    (idx.iter().enumerate())
                        .filter(|(_, a)| **a != 0)
                        .filter_map(|(k, &a)| Some(prop(vars.get(k)?, a, hs.get(k))))
                        .collect::<Vec<_>>()
                };
                let ante = side(&r.antecedent, &fis.inputs, &r.hedges).join(join);
                let cons = side(&r.consequent, &fis.outputs, &r.consequent_hedges).join(", ");
                let s = strengths
                    .get(i)
                    .map_or(String::new(), |s| format!("  [{s:.2}]"));
                ui.label(format!(
                    "{}. if {ante} then {cons} ({}){s}",
                    i + 1,
                    r.weight
                ))
                .widget_info(|| {
                    egui::WidgetInfo::labeled(egui::Role::Label, true, format!("rule {}", i + 1))
                });
            }
        });
}

fn var(f: &Fis, k: usize) -> &crate::fuzzy::Variable {
    if k < f.inputs.len() {
        &f.inputs[k]
    } else {
        &f.outputs[k - f.inputs.len()]
    }
}
/// The units of variable `k` (inputs first, `n_inputs` of them) of the local regulator's
/// fuzzy system, in which its sets' parameters are given (Eqs. 5–6 and the scenario's scales).
fn variable_units(k: usize, n_inputs: usize) -> &'static str {
    match (k, n_inputs) {
        (0, 2) => {
            "parameters in the input's units: error_scale · e, dimensionless (e: the joint error, rad)"
        }
        (1, 2) => {
            "parameters in the input's units: error_change_scale · Δe, dimensionless (Δe: the \
             error's change over one sample, rad)"
        }
        (2, 2) => {
            "parameters in the output's units: dimensionless (Δu_local = k_fuzzy · output_scale \
             · output, V)"
        }
        _ => "parameters in the variable's own units (its range above)",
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

/// The membership functions of variable `k` as a plot: dragging a curve moves it (primary
/// button) or widens and narrows it about its centre (Shift or the secondary button).
fn mf_plot(ui: &mut Ui, fis: &Fis, k: usize, edited: &mut Fis, drag: &mut bool, inputs: AtCursor) {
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
            for mf in v.mfs.iter().filter(|m| !m.kind.is_sugeno_output()) {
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
}
