//! The plots tab: ZMP, capture point, joint errors, corrections, gains and the margin to the
//! sole edge over time (decimated by [`crate::workbench::plot_data`]), and the ZMP path under
//! the feet. Every plot has a title, axis labels with units and one unit; the time plots share
//! one time axis in ms (linked zoom and pan; double-click resets); each plot's legend is a row
//! of checkboxes above it (outside the data) that shows or hides a series; the plots reflow
//! into one or two columns in a vertical scroll area, so none is cut off.

use super::RED;
use crate::sim::Recording;
use crate::workbench::plot_data::{self, Win, finite};
use crate::workbench::{App, RunResult};
use egui::{Color32, RichText, Ui};
use egui_plot::{
    AxisHints, GridMark, HLine, Line, LineStyle, Plot, PlotPoints, Points, Polygon, VLine,
};
use std::collections::HashSet;

/// The accessible label of a plot's area: its title and this suffix (the tests find the plots
/// by it).
pub const PLOT_LABEL_SUFFIX: &str = " (plot)";

/// The egui id of the plot titled `title` (its zoom and pan live in egui's memory under it).
pub fn plot_id(title: &str) -> egui::Id {
    egui::Id::unique(("halfstep plot", title))
}

/// Height of one plot's data area, px.
const PLOT_H: f32 = 190.0;

/// Width from which the plots reflow into two columns, px.
const TWO_COLUMNS_PX: f32 = 900.0;

/// Distinct colours for series on the dark theme (Okabe–Ito, brightened, then a few more): a
/// plot with more series than this repeats them, and its checkboxes pick what is shown.
const PALETTE: [Color32; 10] = [
    Color32::from_rgb(86, 180, 233),
    Color32::from_rgb(230, 159, 0),
    Color32::from_rgb(0, 190, 140),
    Color32::from_rgb(240, 228, 66),
    Color32::from_rgb(204, 121, 167),
    Color32::from_rgb(235, 100, 40),
    Color32::from_rgb(140, 150, 255),
    Color32::from_rgb(170, 170, 170),
    Color32::from_rgb(160, 230, 160),
    Color32::from_rgb(255, 255, 255),
];

/// Plot colours matching the 3D view's palette: ZMP reference blue, ZMP orange, capture point
/// purple, its reference light purple.
const ZMP_REF: Color32 = Color32::from_rgb(60, 130, 240);
const ZMP_TRUE: Color32 = Color32::from_rgb(242, 115, 0);
const XI: Color32 = Color32::from_rgb(190, 80, 230);
const XI_REF: Color32 = Color32::from_rgb(189, 153, 235);
const ZONE: Color32 = Color32::from_rgb(130, 130, 130);
/// A walk's heel strikes (the time panel's marker colour).
const HEEL_STRIKE: Color32 = Color32::from_rgb(90, 190, 90);

/// One curve of a time plot: its legend name, look, recording and value at sample `i`.
struct Curve<'a> {
    name: String,
    color: Color32,
    style: LineStyle,
    rec: &'a Recording,
    f: Box<dyn Fn(usize) -> f64 + 'a>,
}

impl<'a> Curve<'a> {
    /// A solid curve.
    fn new(
        name: impl Into<String>,
        color: Color32,
        rec: &'a Recording,
        f: impl Fn(usize) -> f64 + 'a,
    ) -> Self {
        Curve {
            name: name.into(),
            color,
            style: LineStyle::Solid,
            rec,
            f: Box::new(f),
        }
    }

    /// The same curve drawn with `style`.
    fn styled(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }
}

/// A plot over time: a title, the y axis' label with its unit, the curves, and an optional
/// horizontal line (name, value).
struct TimePlot<'a> {
    title: String,
    y_label: &'static str,
    curves: Vec<Curve<'a>>,
    hline: Option<(&'static str, f64)>,
}

/// What every time plot shares: the link group, the cursor, the run's time span (every plot's
/// automatic x range, so all show the same times, with or without data) and the column width.
struct Shared {
    link: egui::Id,
    cursor_ms: f64,
    span_ms: (f64, f64),
    width: f32,
    /// A walk's heel strikes, ms (a dashed line each; every value of a walk's sample is in its
    /// step's frame, so positions jump there).
    strikes_ms: Vec<f64>,
}

/// The visible range and size of plot `p`.
fn win_of(p: &egui_plot::PlotUi) -> Win {
    let t = p.transform();
    let (b, w, h) = (t.bounds(), t.frame().width(), t.frame().height());
    Win::new(
        b.min()[0],
        b.max()[0],
        f64::from(w),
        b.max()[1] - b.min()[1],
        f64::from(h),
    )
}

/// The plots tab.
pub fn ui(ui: &mut Ui, app: &mut App) {
    if app.run.is_none() {
        ui.label("no recording");
        return;
    }
    super::stale_note(ui, app);
    let clicked = plots_ui(ui, app);
    if let Some(x) = clicked {
        let i = (x / (app.dt() * 1e3)).round().max(0.0) as usize;
        app.set_cursor(i);
    }
}

/// The plots in their scroll area; returns the time clicked in one, ms.
fn plots_ui(ui: &mut Ui, app: &App) -> Option<f64> {
    let run = app.run.as_ref()?;
    let ghost = app.show_ghost.then_some(app.ghost.as_ref()).flatten();
    let plots = time_plots(app, run, ghost);
    let avail = ui.available_width();
    let columns = if avail >= TWO_COLUMNS_PX { 2 } else { 1 };
    let shared = Shared {
        link: ui.make_persistent_id("plotlink"),
        cursor_ms: app.cursor_ms(),
        span_ms: (
            run.rec.t.first().map_or(0.0, |t| finite(t * 1e3)),
            run.rec.t.last().map_or(0.0, |t| finite(t * 1e3)),
        ),
        width: (avail / columns as f32 - 16.0).max(160.0),
        strikes_ms: run
            .heel_strikes()
            .iter()
            .map(|&(_, i)| i as f64 * app.dt() * 1e3)
            .collect(),
    };
    let mut clicked: Option<f64> = None;
    egui::ScrollArea::vertical()
        .id_salt("plots scroll")
        .auto_shrink([false, false])
        .show(ui, |ui| {
            let mut it = plots.iter();
            loop {
                let row: Vec<&TimePlot> = it.by_ref().take(columns).collect();
                if row.is_empty() {
                    break;
                }
                ui.horizontal_top(|ui| {
                    for p in row {
                        ui.vertical(|ui| {
                            ui.set_width(shared.width);
                            if let Some(t) = time_plot(ui, p, &shared) {
                                clicked = Some(t);
                            }
                        });
                    }
                });
                ui.add_space(6.0);
            }
            ui.vertical(|ui| {
                ui.set_width(shared.width);
                zmp_path(ui, &run.rec, app.cursor, shared.width);
            });
        });
    clicked
}

/// The time plots of a run (and the previous run's ZMP), in the order shown.
fn time_plots<'a>(
    app: &App,
    run: &'a RunResult,
    ghost: Option<&'a RunResult>,
) -> Vec<TimePlot<'a>> {
    let rec = &run.rec;
    let zone = app.scenario.control.zone_mm;
    let mut v = Vec::new();
    for (axis, xy) in [(0usize, "x"), (1, "y")] {
        let mut curves = vec![
            Curve::new("reference", ZMP_REF, rec, move |i| {
                rec.zmp_ref[i][axis] * 1e3
            }),
            Curve::new("zone +", ZONE, rec, move |i| {
                rec.zmp_ref[i][axis] * 1e3 + zone
            })
            .styled(LineStyle::dashed_loose()),
            Curve::new("zone −", ZONE, rec, move |i| {
                rec.zmp_ref[i][axis] * 1e3 - zone
            })
            .styled(LineStyle::dashed_loose()),
            Curve::new("ZMP (true)", ZMP_TRUE, rec, move |i| {
                finite(rec.zmp[i][axis] * 1e3)
            }),
            Curve::new("ZMP sensed", PALETTE[3], rec, move |i| {
                sensed_mm(rec, i, axis)
            })
            .styled(LineStyle::dashed_dense()),
        ];
        if let Some(g) = ghost {
            let gr = &g.rec;
            curves.push(
                Curve::new("previous run", PALETTE[7], gr, move |i| {
                    gr.zmp[i][axis] * 1e3
                })
                .styled(LineStyle::dotted_loose()),
            );
        }
        v.push(TimePlot {
            title: format!("ZMP {xy}: reference, zone and actual"),
            y_label: if axis == 0 {
                "ZMP x [mm]"
            } else {
                "ZMP y [mm]"
            },
            curves,
            hline: None,
        });
    }
    for (axis, xy) in [(0usize, "x"), (1, "y")] {
        let at =
            move |v: &'a [[f64; 2]], i: usize| v.get(i).map_or(f64::NAN, |z| finite(z[axis] * 1e3));
        v.push(TimePlot {
            title: format!("ZMP and capture point ξ, {xy}"),
            y_label: if axis == 0 { "x [mm]" } else { "y [mm]" },
            curves: vec![
                Curve::new("ZMP ref", ZMP_REF, rec, move |i| at(&rec.zmp_ref, i)),
                Curve::new("ZMP true", ZMP_TRUE, rec, move |i| at(&rec.zmp, i)),
                Curve::new("ZMP sensed", PALETTE[3], rec, move |i| {
                    sensed_mm(rec, i, axis)
                })
                .styled(LineStyle::dashed_dense()),
                Curve::new("ξ ref", XI_REF, rec, move |i| {
                    at(&rec.capture_point_ref, i)
                }),
                Curve::new("ξ capture point", XI, rec, move |i| {
                    at(&rec.capture_point, i)
                }),
            ],
            hline: None,
        });
    }
    let joints = app.scenario.control.local_joints.iter().copied();
    let joints: Vec<usize> = joints.filter(|&j| (1..=rec.nv).contains(&j)).collect();
    v.push(TimePlot {
        title: "Joint errors of the local joints (reference − actual)".into(),
        y_label: "error [deg]",
        curves: joints
            .iter()
            .enumerate()
            .map(|(k, &j)| {
                Curve::new(
                    format!("joint {j}"),
                    PALETTE[k % PALETTE.len()],
                    rec,
                    move |i| {
                        (rec.row(&rec.q_ref, i)[j - 1] - rec.row(&rec.q, i)[j - 1]).to_degrees()
                    },
                )
            })
            .collect(),
        hline: None,
    });
    v.push(TimePlot {
        title: "Corrections Δu_ZMP and Δu_local (sum over joints)".into(),
        y_label: "Δu [V]",
        curves: vec![
            Curve::new("Δu_ZMP", PALETTE[0], rec, |i| {
                rec.row(&rec.du_zmp, i).iter().sum()
            }),
            Curve::new("Δu_local", PALETTE[1], rec, |i| {
                rec.row(&rec.du_local, i).iter().sum()
            }),
        ],
        hline: None,
    });
    for (prefix, title, unit) in [
        ("kp_zmp_", "ZMP regulator gains k_p (Table 1)", "k_p [V/mm]"),
        ("kp_local_", "Local PID gains k_p (Table 2)", "k_p [V/rad]"),
        ("k_fuzzy", "Fuzzy output scale k_fuzzy", "k_fuzzy [1]"),
    ] {
        v.push(TimePlot {
            title: title.into(),
            y_label: unit,
            curves: gain_curves(rec, prefix),
            hline: None,
        });
    }
    v.push(TimePlot {
        title: "ZMP margin to the sole edge".into(),
        y_label: "margin [mm]",
        curves: vec![Curve::new("margin", PALETTE[2], rec, |i| margin_mm(rec, i))],
        hline: Some(("edge", 0.0)),
    });
    v
}

/// The recorded gains whose names start with `prefix`, one curve each ("joint 7" for
/// "kp_zmp_7"), in distinct colours.
fn gain_curves<'a>(rec: &'a Recording, prefix: &str) -> Vec<Curve<'a>> {
    let g = rec.gain_names.len();
    rec.gain_names
        .iter()
        .enumerate()
        .filter(|(_, n)| n.starts_with(prefix))
        .enumerate()
        .map(|(c, (k, name))| {
            let short = name.strip_prefix(prefix).filter(|s| !s.is_empty());
            let label = short.map_or(name.clone(), |j| format!("joint {j}"));
            Curve::new(label, PALETTE[c % PALETTE.len()], rec, move |i| {
                rec.gains.get(i * g + k).copied().unwrap_or(f64::NAN)
            })
        })
        .collect()
}

/// A plot's title, strong, above it.
fn title(ui: &mut Ui, text: &str) {
    ui.label(RichText::new(text).strong());
}

/// One time plot: title, legend (checkboxes that show or hide a series), the plot with the
/// cursor line. Returns the time clicked, ms.
fn time_plot(ui: &mut Ui, tp: &TimePlot, sh: &Shared) -> Option<f64> {
    title(ui, &tp.title);
    let hidden_id = ui.make_persistent_id(("hidden series", &tp.title));
    let mut hidden: HashSet<String> = ui.data(|d| d.get_temp(hidden_id)).unwrap_or_default();
    let before = hidden.len();
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 10.0;
        for c in &tp.curves {
            let mut on = !hidden.contains(&c.name);
            let text = RichText::new(&c.name).color(c.color).small();
            if ui.checkbox(&mut on, text).changed() {
                if on {
                    hidden.remove(&c.name);
                } else {
                    hidden.insert(c.name.clone());
                }
            }
        }
    });
    if hidden.len() != before {
        ui.data_mut(|d| d.insert_temp(hidden_id, hidden.clone()));
    }
    let has_data = |c: &Curve| (0..c.rec.len()).any(|i| (c.f)(i).is_finite());
    if !tp.curves.iter().any(has_data) {
        ui.small("no data in this run");
    }
    let x_axis = AxisHints::new_x()
        .label("t [ms]")
        .formatter(|m: GridMark, _r: &std::ops::RangeInclusive<f64>| {
            plot_data::ms_label(m.value, m.step_size)
        })
        .label_spacing(40.0..=55.0);
    let r = Plot::new(&tp.title)
        .id(plot_id(&tp.title))
        .height(PLOT_H)
        .width(sh.width)
        .custom_x_axes(vec![x_axis])
        .x_grid_spacer(egui_plot::uniform_grid_spacer(|g| {
            plot_data::time_steps_ms(g.base_step_size)
        }))
        .y_axis_label(tp.y_label)
        .y_axis_min_width(44.0)
        .include_x(if sh.span_ms.0.is_finite() {
            sh.span_ms.0
        } else {
            0.0
        })
        .include_x(if sh.span_ms.1.is_finite() {
            sh.span_ms.1
        } else {
            0.0
        })
        .link_axis(sh.link, [true, false])
        .link_cursor(sh.link, [true, false])
        .allow_scroll(false)
        .show(ui, |p| {
            let w = win_of(p);
            for c in tp.curves.iter().filter(|c| !hidden.contains(&c.name)) {
                let pts: PlotPoints = plot_data::series(c.rec, w, &c.f).into();
                p.line(Line::new(c.name.clone(), pts).color(c.color).style(c.style));
            }
            if let Some((name, y)) = tp.hline {
                p.hline(HLine::new(name, y).color(RED));
            }
            for &t in &sh.strikes_ms {
                p.vline(
                    VLine::new("heel strike", t)
                        .color(HEEL_STRIKE)
                        .style(LineStyle::dashed_dense()),
                );
            }
            p.vline(VLine::new("cursor", sh.cursor_ms).color(Color32::GRAY));
            p.pointer_coordinate()
        });
    let label = format!("{}{PLOT_LABEL_SUFFIX}", tp.title);
    r.response
        .widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, &label));
    (r.response.clicked())
        .then_some(r.inner)
        .flatten()
        .map(|c| c.x)
}

/// The sensed ZMP (what the regulators read) at sample `i` along `axis` (0 x, 1 y), mm; NaN
/// when the recording has none.
fn sensed_mm(rec: &Recording, i: usize, axis: usize) -> f64 {
    rec.zmp_sensed
        .get(i)
        .map_or(f64::NAN, |z| finite(z[axis] * 1e3))
}

/// Signed distance of the ZMP to the support polygon's edge, mm (negative outside; NaN when
/// there is no polygon or no finite ZMP): [`crate::dynamics::Polygon::signed_distance`].
fn margin_mm(rec: &Recording, i: usize) -> f64 {
    let (Some(p), Some(poly)) = (rec.zmp.get(i), rec.support.get(i)) else {
        return f64::NAN;
    };
    if poly.points().len() < 3 || !p[0].is_finite() {
        return f64::NAN;
    }
    poly.signed_distance(*p) * 1e3
}

/// The title of the ZMP path plot (not a time plot).
pub const ZMP_PATH_TITLE: &str = "ZMP path under the feet (top view)";

/// The ZMP path under the feet (x/y, mm, in the world: a walk's samples by their step frames),
/// with the support polygon at the cursor and a walk's footholds and one-step capture landings
/// (crosses, each with a line from its step's planned foothold); its legend is a row of
/// coloured names above it.
fn zmp_path(ui: &mut Ui, rec: &Recording, cursor: usize, width: f32) {
    use crate::pose::world_xy;
    title(ui, ZMP_PATH_TITLE);
    let support = Color32::from_rgb(120, 120, 120);
    let walk = crate::pose::is_walk(rec);
    let (mut planned, mut actual) = (Vec::new(), Vec::new());
    crate::pose::footholds_into(rec, rec.len(), &mut planned, &mut actual);
    let mut capture = Vec::new();
    crate::pose::capture_landings_into(rec, rec.len(), &mut capture);
    let capture_c = PALETTE[4];
    let mm =
        |v: &[[f64; 2]]| -> Vec<[f64; 2]> { v.iter().map(|q| [q[0] * 1e3, q[1] * 1e3]).collect() };
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 10.0;
        let mut names = vec![
            ("support polygon at the cursor", support),
            ("ZMP reference", ZMP_REF),
            ("ZMP", ZMP_TRUE),
            ("ZMP at the cursor", PALETTE[3]),
        ];
        if walk {
            names.extend([
                ("planned foothold", PALETTE[2]),
                ("actual foothold", RED),
                ("one-step capture landing", capture_c),
            ]);
        }
        for (name, c) in names {
            ui.label(RichText::new(name).color(c).small());
        }
    });
    let r = Plot::new("zmp path")
        .id(plot_id(ZMP_PATH_TITLE))
        .height(PLOT_H * 1.4)
        .width(width)
        .data_aspect(1.0)
        .x_axis_label("x [mm]")
        .y_axis_label("y [mm]")
        .y_axis_min_width(44.0)
        .allow_scroll(false)
        .show(ui, |p| {
            if let Some(poly) = rec.support.get(cursor) {
                let pts: Vec<[f64; 2]> = poly
                    .points()
                    .iter()
                    .map(|q| world_xy(rec, cursor, *q))
                    .map(|q| [q[0] * 1e3, q[1] * 1e3])
                    .collect();
                p.polygon(Polygon::new("support polygon", pts).stroke((1.5, support)));
            }
            let path = |f: &dyn Fn(usize) -> [f64; 2]| -> PlotPoints<'static> {
                (0..rec.len())
                    .map(f)
                    .filter(|q| q[0].is_finite() && q[1].is_finite())
                    .map(|q| [q[0] * 1e3, q[1] * 1e3])
                    .collect::<Vec<_>>()
                    .into()
            };
            let zmp_ref = |i| world_xy(rec, i, rec.zmp_ref[i]);
            p.line(Line::new("ZMP reference", path(&zmp_ref)).color(ZMP_REF));
            p.line(Line::new("ZMP", path(&|i| world_xy(rec, i, rec.zmp[i]))).color(ZMP_TRUE));
            if walk {
                p.points(
                    Points::new("planned foothold", mm(&planned))
                        .radius(5.0)
                        .filled(false)
                        .color(PALETTE[2]),
                );
                p.points(
                    Points::new("actual foothold", mm(&actual))
                        .radius(4.0)
                        .color(RED),
                );
                for pl in &capture {
                    p.line(
                        Line::new("one-step capture landing", mm(pl))
                            .width(1.0)
                            .color(capture_c),
                    );
                }
                let landings: Vec<[f64; 2]> = capture.iter().map(|pl| pl[1]).collect();
                p.points(
                    Points::new("one-step capture landing", mm(&landings))
                        .shape(egui_plot::MarkerShape::Cross)
                        .radius(5.0)
                        .color(capture_c),
                );
            }
            if let Some(z) = rec
                .zmp
                .get(cursor)
                .map(|z| world_xy(rec, cursor, *z))
                .filter(|z| z[0].is_finite() && z[1].is_finite())
            {
                p.points(
                    Points::new("ZMP at the cursor", vec![[z[0] * 1e3, z[1] * 1e3]])
                        .radius(4.0)
                        .color(PALETTE[3]),
                );
            }
        });
    let label = format!("{ZMP_PATH_TITLE}{PLOT_LABEL_SUFFIX}");
    r.response
        .widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, &label));
}
