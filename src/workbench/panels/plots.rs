//! The plots tab: ZMP, capture point, joint errors, corrections, gains, the ZMP path and the
//! margin to the sole edge, over time (decimated by [`crate::workbench::plot_data`]).

use super::{RED, legend};
use crate::model::NJ;
use crate::sim::Recording;
use crate::workbench::App;
use crate::workbench::plot_data::{self, Win, finite};
use egui::{Color32, Ui};
use egui_plot::{Line, LineStyle, Plot, PlotPoints, Points, Polygon, VLine};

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

/// [`plot_data::series`] as plot points.
fn series(rec: &Recording, w: Win, f: impl Fn(usize) -> f64) -> PlotPoints<'static> {
    plot_data::series(rec, w, f).into()
}

/// The plots tab.
pub fn ui(ui: &mut Ui, app: &mut App) {
    let Some(run) = &app.run else {
        ui.label("no recording");
        return;
    };
    let rec = &run.rec;
    let ghost = app.show_ghost.then_some(app.ghost.as_ref()).flatten();
    let cursor_ms = app.cursor_ms();
    let zone = app.scenario.control.zone_mm;
    let link = ui.make_persistent_id("plotlink");
    let h = ((ui.available_height() - 40.0) / 3.0).max(110.0);
    let mut clicked: Option<f64> = None;
    let half = (ui.available_width() / 2.0 - 12.0).max(120.0);
    let mut plot = |ui: &mut Ui, id: &str, build: &dyn Fn(&mut egui_plot::PlotUi, Win)| {
        let r = Plot::new(id)
            .height(h)
            .width(half)
            .x_axis_label("t [ms]")
            .y_axis_label(id)
            .legend(legend())
            .link_axis(link, [true, false])
            .link_cursor(link, [true, false])
            .allow_scroll(false)
            .show(ui, |p| {
                let w = win_of(p);
                build(p, w);
                p.vline(VLine::new("cursor", cursor_ms).color(Color32::GRAY));
                p.pointer_coordinate()
            });
        if r.response.clicked()
            && let Some(c) = r.inner
        {
            clicked = Some(c.x);
        }
    };
    egui::ScrollArea::vertical().show(ui, |ui| {
        ui.horizontal(|ui| {
            for (axis, name) in [(0usize, "ZMP x [mm]"), (1, "ZMP y [mm]")] {
                plot(ui, name, &|p, w| {
                    zmp_axis(p, w, rec, ghost, axis, name, zone);
                });
            }
        });
        ui.horizontal(|ui| {
            for (axis, name) in [
                (0usize, "ZMP and capture point x [mm]"),
                (1, "ZMP and capture point y [mm]"),
            ] {
                plot(ui, name, &|p, w| zmp_and_capture_point(p, w, rec, axis));
            }
        });
        ui.horizontal(|ui| {
            plot(ui, "joint errors [deg]", &|p, w| {
                for &j in &app.scenario.control.local_joints {
                    if j == 0 || j > NJ {
                        continue;
                    }
                    p.line(Line::new(
                        format!("joint {j}"),
                        series(rec, w, |i| {
                            (Recording::row(&rec.q_ref, i)[j - 1]
                                - Recording::row(&rec.q, i)[j - 1])
                                .to_degrees()
                        }),
                    ));
                }
            });
            plot(ui, "Δu_ZMP and Δu_local (sum over joints)", &|p, w| {
                p.line(Line::new(
                    "Δu_ZMP",
                    series(rec, w, |i| Recording::row(&rec.du_zmp, i).iter().sum()),
                ));
                p.line(Line::new(
                    "Δu_local",
                    series(rec, w, |i| Recording::row(&rec.du_local, i).iter().sum()),
                ));
            });
        });
        ui.horizontal(|ui| {
            plot(ui, "gains and k_fuzzy", &|p, w| {
                let g = rec.gain_names.len();
                for (k, name) in rec.gain_names.iter().enumerate() {
                    if name.starts_with("kd") || name.starts_with("ki") {
                        continue;
                    }
                    p.line(Line::new(
                        name.clone(),
                        series(rec, w, |i| {
                            rec.gains.get(i * g + k).copied().unwrap_or(f64::NAN)
                        }),
                    ));
                }
            });
            zmp_path(ui, rec, app.cursor, h);
        });
        ui.horizontal(|ui| {
            plot(ui, "ZMP margin to the sole edge [mm]", &|p, w| {
                p.line(Line::new("margin", series(rec, w, |i| margin_mm(rec, i))));
                p.hline(egui_plot::HLine::new("edge", 0.0).color(RED));
            });
        });
    });
    if let Some(x) = clicked {
        let i = (x / (app.dt() * 1e3)).round().max(0.0) as usize;
        app.set_cursor(i);
    }
}

/// The sensed ZMP (what the regulators read) at sample `i` along `axis` (0 x, 1 y), mm; NaN
/// when the recording has none.
fn sensed_mm(rec: &Recording, i: usize, axis: usize) -> f64 {
    rec.zmp_sensed
        .get(i)
        .map_or(f64::NAN, |z| finite(z[axis] * 1e3))
}

/// One axis (0 x, 1 y) of the capture point ξ (actual and reference) with the ZMP (true,
/// sensed, reference), mm over ms: ξ should lead the ZMP and stay in the reachable region.
fn zmp_and_capture_point(p: &mut egui_plot::PlotUi, w: Win, rec: &Recording, axis: usize) {
    let at = |v: &Vec<[f64; 2]>, i: usize| v.get(i).map_or(f64::NAN, |z| finite(z[axis] * 1e3));
    p.line(Line::new("ZMP ref", series(rec, w, |i| at(&rec.zmp_ref, i))).color(ZMP_REF));
    p.line(Line::new("ZMP true", series(rec, w, |i| at(&rec.zmp, i))).color(ZMP_TRUE));
    p.line(
        Line::new("ZMP sensed", series(rec, w, |i| sensed_mm(rec, i, axis)))
            .color(ZMP_TRUE.gamma_multiply(0.6))
            .style(LineStyle::dashed_dense()),
    );
    p.line(Line::new("ξ ref", series(rec, w, |i| at(&rec.capture_point_ref, i))).color(XI_REF));
    p.line(
        Line::new(
            "ξ capture point",
            series(rec, w, |i| at(&rec.capture_point, i)),
        )
        .color(XI),
    );
}

/// Plot colours matching the 3D view's palette: ZMP reference blue, ZMP orange, capture point
/// purple, its reference light purple.
const ZMP_REF: Color32 = Color32::from_rgb(13, 89, 217);
const ZMP_TRUE: Color32 = Color32::from_rgb(242, 115, 0);
const XI: Color32 = Color32::from_rgb(128, 0, 158);
const XI_REF: Color32 = Color32::from_rgb(189, 153, 235);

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

/// One axis (0 x, 1 y) of the ZMP: reference, zone, true, sensed and the previous run's, mm.
fn zmp_axis(
    p: &mut egui_plot::PlotUi,
    w: Win,
    rec: &Recording,
    ghost: Option<&crate::workbench::RunResult>,
    axis: usize,
    name: &str,
    zone: f64,
) {
    p.line(Line::new(
        "reference",
        series(rec, w, |i| rec.zmp_ref[i][axis] * 1e3),
    ));
    p.line(
        Line::new(
            "zone +",
            series(rec, w, |i| rec.zmp_ref[i][axis] * 1e3 + zone),
        )
        .color(Color32::DARK_GRAY),
    );
    p.line(
        Line::new(
            "zone -",
            series(rec, w, |i| rec.zmp_ref[i][axis] * 1e3 - zone),
        )
        .color(Color32::DARK_GRAY),
    );
    p.line(Line::new(
        name.to_string(),
        series(rec, w, |i| finite(rec.zmp[i][axis] * 1e3)),
    ));
    p.line(
        Line::new("sensed", series(rec, w, |i| sensed_mm(rec, i, axis)))
            .style(LineStyle::dashed_dense()),
    );
    if let Some(g) = ghost {
        p.line(
            Line::new(
                "previous run",
                series(&g.rec, w, |i| g.rec.zmp[i][axis] * 1e3),
            )
            .style(LineStyle::dotted_loose()),
        );
    }
}

/// The ZMP path under the feet (x/y, mm), with the support polygon at the cursor.
fn zmp_path(ui: &mut Ui, rec: &Recording, cursor: usize, h: f32) {
    // ZMP path under the feet (x/y), with the sole outline at the cursor.
    Plot::new("zmp path")
        .height(h)
        .width(ui.available_width() - 8.0)
        .data_aspect(1.0)
        .legend(legend())
        .show(ui, |p| {
            if let Some(poly) = rec.support.get(cursor) {
                let pts: Vec<[f64; 2]> = poly
                    .points()
                    .iter()
                    .map(|q| [q[0] * 1e3, q[1] * 1e3])
                    .collect();
                p.polygon(Polygon::new("support", pts));
            }
            let path = |f: &dyn Fn(usize) -> [f64; 2]| -> PlotPoints<'static> {
                (0..rec.len())
                    .map(f)
                    .filter(|q| q[0].is_finite() && q[1].is_finite())
                    .map(|q| [q[0] * 1e3, q[1] * 1e3])
                    .collect::<Vec<_>>()
                    .into()
            };
            p.line(Line::new("ZMP ref path [mm]", path(&|i| rec.zmp_ref[i])));
            p.line(Line::new("ZMP path [mm]", path(&|i| rec.zmp[i])));
            if let Some(z) = rec.zmp.get(cursor) {
                p.points(Points::new("now", vec![[z[0] * 1e3, z[1] * 1e3]]).radius(4.0));
            }
        });
}
