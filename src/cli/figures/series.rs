//! Time-series figures of the runs: the ZMP against time with the zone band (the paper's Figs.
//! 10–11 as time series), the perturbed joints' errors of the four runs of `compare`, and the
//! corrective effort over time.

use super::super::CliResult;
use super::caption::{LegendItem, Mark, rgb8};
use super::output::Plot;
use super::plots::{DESC_PX, SERIES, TICK_PX, frame, padded, rgb};
use halfstep::render::font::FAMILY;
use halfstep::sim::Recording;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The cumulative corrective effort of a run at each sample: Σ over samples up to it and over
/// the joints of (Δu_ZMP + Δu_local)² · dt, V²·s (the metrics' `effort` is the last value).
pub(super) fn cumulative_effort(rec: &Recording) -> Vec<f64> {
    let mut acc = 0.0;
    (0..rec.len())
        .map(|i| {
            for j in 0..rec.nv {
                let du = rec.du_zmp[i * rec.nv + j] + rec.du_local[i * rec.nv + j];
                acc += du * du * rec.dt;
            }
            acc
        })
        .collect()
}

/// Joint `j`'s error q − q_ref at sample `i`, deg.
fn joint_error_deg(rec: &Recording, i: usize, j: usize) -> f64 {
    (rec.row(&rec.q, i)[j] - rec.row(&rec.q_ref, i)[j]).to_degrees()
}

/// The norm of the perturbed joints' errors at sample `i`, deg (as the metrics compute it).
pub(super) fn perturbed_norm_deg(rec: &Recording, i: usize, joints: &[usize]) -> f64 {
    joints
        .iter()
        .map(|&j| joint_error_deg(rec, i, j).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The range of a set of values (0..1 when empty).
fn range_of(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = vals
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo > hi { (0.0, 1.0) } else { (lo, hi) }
}

/// The last sample's time over several runs, ms (1 when none).
fn end_ms(recs: &[&Recording]) -> f64 {
    let t = recs
        .iter()
        .filter_map(|r| r.t.last())
        .fold(0.0_f64, |m, &t| m.max(t));
    if t > 0.0 { t * 1e3 } else { 1.0 }
}

/// ZMP x and y against time, one run: reference, actual (true), sensed, and the zone band
/// around the reference.
pub(super) struct ZmpTimePlot<'a> {
    /// The run.
    pub rec: &'a Recording,
    /// The figure's title.
    pub title: String,
    /// Half-width of the zone, mm.
    pub zone_mm: f64,
    /// The renderer's colours of the reference and the actual ZMP.
    pub palette: &'a halfstep::scene::Palette,
}

impl Plot for ZmpTimePlot<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 860)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> CliResult
    where
        DB::ErrorType: 'static,
    {
        let (c_ref, c_act) = (rgb8(self.palette.zmp_ref), rgb8(self.palette.zmp_actual));
        let c_sensed = [110, 110, 110];
        let legend = [
            LegendItem::new("reference ZMP", c_ref, Mark::Line),
            LegendItem::new("actual ZMP (ground reaction)", c_act, Mark::Line),
            LegendItem::new(
                "sensed ZMP (what the regulators read)",
                c_sensed,
                Mark::Dashed,
            ),
            LegendItem::new(
                format!("zone: reference ± {} mm", self.zone_mm),
                c_ref,
                Mark::Area,
            ),
        ];
        let area = frame(root, &self.title, &legend)?;
        let rec = self.rec;
        let t_end = end_ms(&[rec]);
        let panels = area.split_evenly((2, 1));
        for (k, (panel, axis)) in panels.iter().zip(["x", "y"]).enumerate() {
            let ms = |i: usize| rec.t[i] * 1e3;
            let mm = |p: &[f64; 2]| p[k] * 1e3;
            let n = rec.len();
            let (lo, hi) = range_of(
                rec.zmp
                    .iter()
                    .chain(&rec.zmp_sensed)
                    .map(mm)
                    .chain(rec.zmp_ref.iter().map(|p| mm(p) - self.zone_mm))
                    .chain(rec.zmp_ref.iter().map(|p| mm(p) + self.zone_mm)),
            );
            let mut chart = ChartBuilder::on(panel)
                .margin(14)
                .x_label_area_size(50)
                .y_label_area_size(80)
                .build_cartesian_2d(0.0..t_end, padded(lo, hi, 0.06))?;
            chart
                .configure_mesh()
                .x_desc("time (ms)")
                .x_label_formatter(&|v| format!("{v:.0}"))
                .y_desc(format!("ZMP {axis} (mm)"))
                .label_style((FAMILY, TICK_PX))
                .axis_desc_style((FAMILY, DESC_PX))
                .light_line_style(RGBColor(238, 238, 238))
                .draw()?;
            let band: Vec<(f64, f64)> = (0..n)
                .map(|i| (ms(i), mm(&rec.zmp_ref[i]) + self.zone_mm))
                .chain(
                    (0..n)
                        .rev()
                        .map(|i| (ms(i), mm(&rec.zmp_ref[i]) - self.zone_mm)),
                )
                .collect();
            chart.draw_series(std::iter::once(Polygon::new(band, rgb(c_ref).mix(0.18))))?;
            chart.draw_series(LineSeries::new(
                (0..n).map(|i| (ms(i), mm(&rec.zmp_ref[i]))),
                rgb(c_ref).stroke_width(3),
            ))?;
            chart.draw_series(DashedLineSeries::new(
                (0..n).map(|i| (ms(i), mm(&rec.zmp_sensed[i]))),
                6,
                4,
                rgb(c_sensed).stroke_width(1),
            ))?;
            chart.draw_series(LineSeries::new(
                (0..n).map(|i| (ms(i), mm(&rec.zmp[i]))),
                rgb(c_act).stroke_width(2),
            ))?;
        }
        Ok(())
    }
}

/// One line per run on a chart over time (ms).
fn runs_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    y_desc: &str,
    t_end: f64,
    series: &[Vec<(f64, f64)>],
) -> CliResult
where
    DB::ErrorType: 'static,
{
    let (lo, hi) = range_of(series.iter().flatten().map(|p| p.1));
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FAMILY, 18))
        .margin(12)
        .x_label_area_size(50)
        .y_label_area_size(76)
        .build_cartesian_2d(0.0..t_end, padded(lo, hi, 0.06))?;
    chart
        .configure_mesh()
        .x_desc("time (ms)")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_desc(y_desc)
        .label_style((FAMILY, TICK_PX))
        .axis_desc_style((FAMILY, DESC_PX))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()?;
    for (k, s) in series.iter().enumerate() {
        let c = rgb(SERIES[k % SERIES.len()]);
        chart.draw_series(LineSeries::new(s.iter().copied(), c.stroke_width(2)))?;
    }
    Ok(())
}

/// The legend of the runs: one line per controller in its colour.
fn runs_legend(runs: &[(&str, &Recording)]) -> Vec<LegendItem> {
    runs.iter()
        .enumerate()
        .map(|(k, (n, _))| LegendItem::new(*n, SERIES[k % SERIES.len()], Mark::Line))
        .collect()
}

/// The perturbed joints' errors q − q_ref against time, one panel per perturbed joint and one
/// for their norm, one line per run.
pub(super) struct PerturbedPlot<'a> {
    /// The runs, named.
    pub runs: &'a [(&'a str, &'a Recording)],
    /// The perturbed joints (0-based indices).
    pub joints: &'a [usize],
}

impl PerturbedPlot<'_> {
    fn grid(&self) -> (usize, usize) {
        let n = self.joints.len() + 1;
        let cols = if n <= 4 { 2 } else { 3 };
        (n.div_ceil(cols), cols)
    }
}

impl Plot for PerturbedPlot<'_> {
    fn size(&self) -> (u32, u32) {
        let (rows, cols) = self.grid();
        (cols as u32 * 640, 110 + rows as u32 * 400)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> CliResult
    where
        DB::ErrorType: 'static,
    {
        let area = frame(
            root,
            "Perturbed joints' errors over the half-step, every controller of the ablation",
            &runs_legend(self.runs),
        )?;
        let recs: Vec<&Recording> = self.runs.iter().map(|r| r.1).collect();
        let t_end = end_ms(&recs);
        let cells = area.split_evenly(self.grid());
        let ms = |r: &Recording, i: usize| r.t[i] * 1e3;
        for (k, &j) in self.joints.iter().enumerate() {
            let s: Vec<Vec<(f64, f64)>> = recs
                .iter()
                .map(|r| {
                    (0..r.len())
                        .map(|i| (ms(r, i), joint_error_deg(r, i, j)))
                        .collect()
                })
                .collect();
            let cap = format!("joint {}", j + 1);
            let desc = format!("joint {} error q − q_ref (deg)", j + 1);
            runs_chart(&cells[k], &cap, &desc, t_end, &s)?;
        }
        let s: Vec<Vec<(f64, f64)>> = recs
            .iter()
            .map(|r| {
                (0..r.len())
                    .map(|i| (ms(r, i), perturbed_norm_deg(r, i, self.joints)))
                    .collect()
            })
            .collect();
        let cap = "norm over the perturbed joints (the metrics' perturbed error)";
        runs_chart(
            &cells[self.joints.len()],
            cap,
            "error norm (deg)",
            t_end,
            &s,
        )?;
        Ok(())
    }
}

/// The cumulative corrective effort against time, one line per run.
pub(super) struct EffortPlot<'a> {
    /// The runs, named.
    pub runs: &'a [(&'a str, &'a Recording)],
}

impl Plot for EffortPlot<'_> {
    fn size(&self) -> (u32, u32) {
        (1100, 680)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> CliResult
    where
        DB::ErrorType: 'static,
    {
        let area = frame(
            root,
            "Corrective effort over the half-step: cumulative Σ (Δu_ZMP + Δu_local)² · dt over all joints",
            &runs_legend(self.runs),
        )?;
        let recs: Vec<&Recording> = self.runs.iter().map(|r| r.1).collect();
        let s: Vec<Vec<(f64, f64)>> = recs
            .iter()
            .map(|r| {
                let e = cumulative_effort(r);
                (0..r.len()).map(|i| (r.t[i] * 1e3, e[i])).collect()
            })
            .collect();
        runs_chart(&area, "", "cumulative effort (V²·s)", end_ms(&recs), &s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::experiment::run_one;
    use halfstep::scenario::Scenario;
    use halfstep::sim::Controller;
    use std::sync::Arc;

    /// The effort curve ends at the metrics' effort, never decreases, and the perturbed norm at
    /// the start and the end is the metrics' perturbed error.
    #[test]
    fn series_agree_with_the_metrics() {
        let sc = Scenario::paper();
        let model = sc.build_model().unwrap();
        let reference = Arc::new(halfstep::gait::reference(&sc, &model).unwrap());
        let (sim, m) = run_one(&sc, &model, reference, Controller::Fuzzy).unwrap();
        let rec = &sim.recording;
        let e = cumulative_effort(rec);
        assert_eq!(e.len(), rec.len());
        assert!(e.windows(2).all(|w| w[1] >= w[0]));
        let last = *e.last().unwrap();
        assert!(
            (last - m.effort).abs() <= 1e-9 * m.effort.max(1.0),
            "{last} vs {}",
            m.effort
        );
        assert!(last > 0.0);
        let joints = sc.perturbation.joint_indices(&model);
        let n = rec.len() - 1;
        assert!((perturbed_norm_deg(rec, 0, &joints) - m.perturbed_error_initial_deg).abs() < 1e-9);
        assert!((perturbed_norm_deg(rec, n, &joints) - m.perturbed_error_final_deg).abs() < 1e-9);
    }
}
