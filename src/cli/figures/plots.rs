//! The fuzzy regulator's figures (Figs. 5–7: membership functions, transfer surface) and the
//! small-disturbance boundary, drawn with plotters; the frame they share (title and legend
//! strip above the plot area, so a legend never covers data).

use super::super::CliResult;
use super::caption::{LegendItem, Mark, draw_legend};
use super::output::Plot;
use halfstep::boundary::Boundary;
use halfstep::fuzzy::Variable;
use halfstep::render::font::FAMILY;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Series colours (category10); the controllers baseline, zmp_only, pid, fuzzy take the first
/// four in that order in every figure.
pub(super) const SERIES: [[u8; 3]; 8] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [23, 190, 207],
];

/// The plotters colour of an sRGB triple.
pub(super) fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// Tick label and axis-description sizes, px.
pub(super) const TICK_PX: u32 = 15;
pub(super) const DESC_PX: u32 = 17;
const TITLE_PX: u32 = 22;

/// Fills `root` white, writes `title` at the top and the legend under it; returns the area left
/// for the plot.
pub(super) fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    legend: &[LegendItem],
) -> CliResult<DrawingArea<DB, Shift>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (w, _) = root.dim_in_pixel();
    root.draw(&Text::new(
        title.to_string(),
        (14, 10),
        (FAMILY, TITLE_PX).into_font().color(&BLACK),
    ))?;
    let mut top = 10 + TITLE_PX as i32 + 10;
    if !legend.is_empty() {
        let rows = super::caption::legend_layout(legend, w).0 as i32;
        let (_, rest) = root.split_vertically(top);
        draw_legend(&rest, legend, w)?;
        top += rows * super::caption::LEGEND_ROW_PX as i32 + 8;
    }
    Ok(root.split_vertically(top).1)
}

/// A range with a little room around `[lo, hi]` (a unit one around a single value).
pub(super) fn padded(lo: f64, hi: f64, frac: f64) -> std::ops::Range<f64> {
    if !(lo.is_finite() && hi.is_finite()) {
        return 0.0..1.0;
    }
    if hi - lo < 1e-12 {
        return lo - 1.0..hi + 1.0;
    }
    let p = (hi - lo) * frac;
    lo - p..hi + p
}

/// Figs. 5–6: one variable's membership functions, a legend naming the sets.
pub(super) struct MfPlot<'a> {
    /// The variable.
    pub var: &'a Variable,
    /// The figure's title.
    pub title: String,
    /// The x axis' description, with the unit.
    pub x_desc: String,
}

impl Plot for MfPlot<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 560)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> CliResult
    where
        DB::ErrorType: 'static,
    {
        let v = self.var;
        let legend: Vec<LegendItem> = v
            .mfs
            .iter()
            .enumerate()
            .map(|(k, m)| LegendItem::new(m.name.clone(), SERIES[k % SERIES.len()], Mark::Line))
            .collect();
        let area = frame(root, &self.title, &legend)?;
        let mut chart = ChartBuilder::on(&area)
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(76)
            .build_cartesian_2d(v.range[0]..v.range[1], 0.0..1.05)?;
        chart
            .configure_mesh()
            .x_desc(self.x_desc.as_str())
            .y_desc("membership degree (1)")
            .label_style((FAMILY, TICK_PX))
            .axis_desc_style((FAMILY, DESC_PX))
            .light_line_style(RGBColor(238, 238, 238))
            .draw()?;
        let n = 400;
        for (k, mf) in v.mfs.iter().enumerate() {
            let c = rgb(SERIES[k % SERIES.len()]);
            let pts = (0..=n).map(|i| {
                let x = v.range[0] + (v.range[1] - v.range[0]) * f64::from(i) / f64::from(n);
                (x, mf.eval(x).clamp(0.0, 1.0))
            });
            chart.draw_series(LineSeries::new(pts, c.stroke_width(3)))?;
        }
        Ok(())
    }
}

/// A perceptual colour map (viridis, 9 stops), `t` in 0..1.
pub(super) fn colormap(t: f64) -> [u8; 3] {
    const STOPS: [[u8; 3]; 9] = [
        [68, 1, 84],
        [71, 44, 122],
        [59, 81, 139],
        [44, 113, 142],
        [33, 144, 141],
        [39, 173, 129],
        [92, 200, 99],
        [170, 220, 50],
        [253, 231, 37],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = t * (STOPS.len() - 1) as f64;
    let i = (f.floor() as usize).min(STOPS.len() - 2);
    let u = f - i as f64;
    [0, 1, 2].map(|k| {
        (f64::from(STOPS[i][k]) * (1.0 - u) + f64::from(STOPS[i + 1][k]) * u).round() as u8
    })
}

/// The zero contour of a grid `z[j * nx + i]` over `xs × ys`: one segment per cell it crosses
/// (linear interpolation on the cell's edges; a saddle cell gives its first two crossings).
pub(super) fn zero_contour(xs: &[f64], ys: &[f64], z: &[f64]) -> Vec<[(f64, f64); 2]> {
    let (nx, ny) = (xs.len(), ys.len());
    let mut out = Vec::new();
    if nx < 2 || ny < 2 || z.len() != nx * ny {
        return out;
    }
    let at = |i: usize, j: usize| z[j * nx + i];
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let mut hits = Vec::with_capacity(4);
            for e in 0..4 {
                let (a, b) = (corners[e], corners[(e + 1) % 4]);
                let (za, zb) = (at(a.0, a.1), at(b.0, b.1));
                if (za > 0.0) != (zb > 0.0) {
                    let t = za / (za - zb);
                    let p = |c: (usize, usize)| (xs[c.0], ys[c.1]);
                    let (pa, pb) = (p(a), p(b));
                    hits.push((pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1)));
                }
            }
            if hits.len() >= 2 {
                out.push([hits[0], hits[1]]);
            }
        }
    }
    out
}

/// Fig. 7: the transfer surface as a heat map with a labelled colour bar and the zero contour.
pub(super) struct SurfacePlot<'a> {
    /// First input's samples.
    pub xs: &'a [f64],
    /// Second input's samples.
    pub ys: &'a [f64],
    /// Outputs, row-major in `ys`.
    pub z: &'a [f64],
    /// The title.
    pub title: String,
    /// The axes' descriptions (x, y) and the colour bar's (the output's name and unit).
    pub desc: [String; 3],
}

impl Plot for SurfacePlot<'_> {
    fn size(&self) -> (u32, u32) {
        (940, 760)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> CliResult
    where
        DB::ErrorType: 'static,
    {
        let legend = [LegendItem::new(
            format!(
                "{} = 0 (zero contour)",
                self.desc[2].split(' ').next().unwrap_or("output")
            ),
            [0, 0, 0],
            Mark::Line,
        )];
        let area = frame(root, &self.title, &legend)?;
        let (nx, ny) = (self.xs.len(), self.ys.len());
        if nx < 2 || ny < 2 || self.z.len() != nx * ny {
            return Ok(());
        }
        let zmin = self.z.iter().copied().fold(f64::INFINITY, f64::min);
        let zmax = self.z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let zr = padded(zmin, zmax, 0.0);
        let (w, _) = area.dim_in_pixel();
        let (main, bar) = area.split_horizontally(w as i32 - 150);
        let (xs, ys) = (self.xs, self.ys);
        let mut chart = ChartBuilder::on(&main)
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(90)
            .build_cartesian_2d(xs[0]..xs[nx - 1], ys[0]..ys[ny - 1])?;
        // Cells centred on the samples, clipped to the range.
        let edge = |v: &[f64], k: usize| -> (f64, f64) {
            let lo = if k == 0 {
                v[0]
            } else {
                0.5 * (v[k - 1] + v[k])
            };
            let hi = if k + 1 == v.len() {
                v[k]
            } else {
                0.5 * (v[k] + v[k + 1])
            };
            (lo, hi)
        };
        let t = |z: f64| (z - zr.start) / (zr.end - zr.start);
        chart.draw_series((0..ny).flat_map(|j| {
            (0..nx).map(move |i| {
                let ((x0, x1), (y0, y1)) = (edge(xs, i), edge(ys, j));
                let c = rgb(colormap(t(self.z[j * nx + i])));
                Rectangle::new([(x0, y0), (x1, y1)], c.filled())
            })
        }))?;
        for seg in zero_contour(xs, ys, self.z) {
            chart.draw_series(std::iter::once(PathElement::new(
                seg.to_vec(),
                BLACK.stroke_width(2),
            )))?;
        }
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(self.desc[0].as_str())
            .y_desc(self.desc[1].as_str())
            .label_style((FAMILY, TICK_PX))
            .axis_desc_style((FAMILY, DESC_PX))
            .draw()?;
        // The colour bar: a chart of its own whose y axis is the output.
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(16)
            .margin_bottom(16 + 56)
            .margin_right(8)
            .y_label_area_size(0)
            .right_y_label_area_size(95)
            .build_cartesian_2d(0.0..1.0, zr.clone())?;
        let steps = 200;
        cb.draw_series((0..steps).map(|k| {
            let (a, b) = (
                f64::from(k) / f64::from(steps),
                f64::from(k + 1) / f64::from(steps),
            );
            let (za, zb) = (
                zr.start + a * (zr.end - zr.start),
                zr.start + b * (zr.end - zr.start),
            );
            Rectangle::new(
                [(0.0, za), (1.0, zb)],
                rgb(colormap(0.5 * (a + b))).filled(),
            )
        }))?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(self.desc[2].as_str())
            .label_style((FAMILY, TICK_PX))
            .axis_desc_style((FAMILY, DESC_PX))
            .draw()?;
        Ok(())
    }
}

/// A sign as text: `+` or `−`.
pub(super) fn sign_text(v: f64) -> &'static str {
    if v < 0.0 { "−" } else { "+" }
}

/// The boundary figure: for each sign pattern (a panel titled with the signs of joints 9, 15,
/// 16, 22) the final perturbed-joint error norm (deg) over the amplitude (deg), one line per
/// controller; filled discs: small (balance kept, error diminishing), rings: balance kept but
/// not small, crosses: balance lost (drawn at the panel's top when off the scale); the largest
/// balance-kept amplitude a solid vertical line, the largest small one a dashed line, in the
/// controller's colour.
pub(super) struct BoundaryPlot<'a>(pub &'a Boundary);

impl Plot for BoundaryPlot<'_> {
    fn size(&self) -> (u32, u32) {
        (1440, 1140)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> CliResult
    where
        DB::ErrorType: 'static,
    {
        let b = self.0;
        let names: Vec<&str> = b
            .patterns
            .first()
            .map(|p| p.curves.iter().map(|c| c.controller).collect())
            .unwrap_or_default();
        let mut legend: Vec<LegendItem> = names
            .iter()
            .enumerate()
            .map(|(k, n)| {
                let shown = if *n == "pid" { "PID" } else { n };
                LegendItem::new(shown, SERIES[k % SERIES.len()], Mark::Line)
            })
            .collect();
        let grey = [40, 40, 40];
        legend.extend([
            LegendItem::new("small: kept, error diminishing", grey, Mark::Dot),
            LegendItem::new("kept, error not diminishing", grey, Mark::Ring),
            LegendItem::new("balance lost (top edge if off scale)", grey, Mark::Cross),
            LegendItem::new("largest balance-kept amplitude", grey, Mark::Line),
            LegendItem::new("largest small amplitude", grey, Mark::Dashed),
        ]);
        let area = frame(
            root,
            "Small-disturbance boundary: final perturbed-joint error vs perturbation amplitude",
            &legend,
        )?;
        let amp_max = b
            .amplitudes_deg
            .iter()
            .copied()
            .filter(|a| a.is_finite())
            .fold(0.0_f64, f64::max);
        let xr = 0.0..if amp_max > 0.0 { amp_max * 1.02 } else { 1.0 };
        let cells = area.split_evenly((2, 2));
        for (pat, cell) in b.patterns.iter().zip(cells.iter()) {
            let kept_max = pat
                .curves
                .iter()
                .flat_map(|c| &c.points)
                .filter(|p| p.balance_kept && p.final_error_deg.is_finite())
                .map(|p| p.final_error_deg)
                .fold(0.0_f64, f64::max);
            let y_top = if kept_max > 0.0 { kept_max * 1.1 } else { 1.0 };
            let title = format!(
                "signs of joints 9, 15, 16, 22: {} {} {} {}",
                sign_text(pat.signs[0]),
                sign_text(pat.signs[1]),
                sign_text(pat.signs[2]),
                sign_text(pat.signs[3])
            );
            let mut chart = ChartBuilder::on(cell)
                .caption(title, (FAMILY, 18))
                .margin(12)
                .x_label_area_size(50)
                .y_label_area_size(70)
                .build_cartesian_2d(xr.clone(), 0.0..y_top)?;
            chart
                .configure_mesh()
                .x_desc("perturbation amplitude (deg)")
                .y_desc("final perturbed-joint error (deg)")
                .label_style((FAMILY, TICK_PX))
                .axis_desc_style((FAMILY, DESC_PX))
                .light_line_style(RGBColor(238, 238, 238))
                .draw()?;
            let clamp_y = |v: f64| {
                if v.is_finite() {
                    v.clamp(0.0, y_top)
                } else {
                    y_top
                }
            };
            // Equal amplitudes of several controllers: offset by a fraction of a step each.
            let step = xr.end / 200.0;
            for (k, c) in pat.curves.iter().enumerate() {
                let col = rgb(SERIES[k % SERIES.len()]);
                let off = (k as f64 - 1.5) * step;
                if let Some(a) = c.balance_deg {
                    chart.draw_series(LineSeries::new(
                        [(a + off, 0.0), (a + off, y_top)],
                        col.stroke_width(2),
                    ))?;
                }
                if let Some(a) = c.small_deg {
                    chart.draw_series(DashedLineSeries::new(
                        [(a + off, 0.0), (a + off, y_top)],
                        8,
                        6,
                        col.stroke_width(2),
                    ))?;
                }
                let kept = c
                    .points
                    .iter()
                    .take_while(|p| p.balance_kept)
                    .filter(|p| p.final_error_deg.is_finite())
                    .map(|p| (p.amplitude_deg, clamp_y(p.final_error_deg)));
                chart.draw_series(LineSeries::new(kept, col.stroke_width(2)))?;
                for p in &c.points {
                    let q = (p.amplitude_deg, clamp_y(p.final_error_deg));
                    if !p.balance_kept {
                        chart.draw_series(std::iter::once(Cross::new(
                            q,
                            5,
                            col.stroke_width(2),
                        )))?;
                    } else if p.small {
                        chart.draw_series(std::iter::once(Circle::new(q, 5, col.filled())))?;
                    } else {
                        chart.draw_series(std::iter::once(Circle::new(
                            q,
                            5,
                            col.stroke_width(2),
                        )))?;
                    }
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colormap_ends() {
        assert_eq!(colormap(0.0), [68, 1, 84]);
        assert_eq!(colormap(1.0), [253, 231, 37]);
        assert_eq!(colormap(f64::NAN), [68, 1, 84]);
    }

    #[test]
    fn zero_contour_of_a_plane_is_its_zero_line() {
        // z = x − 0.5 on [0, 1]²: the contour is the line x = 0.5.
        let xs: Vec<f64> = (0..11).map(|i| f64::from(i) / 10.0).collect();
        let z: Vec<f64> = (0..11).flat_map(|_| xs.iter().map(|x| x - 0.55)).collect();
        let segs = zero_contour(&xs, &xs, &z);
        assert_eq!(segs.len(), 10);
        for s in segs {
            for p in s {
                assert!((p.0 - 0.55).abs() < 1e-12, "{p:?}");
            }
        }
    }

    #[test]
    fn padded_ranges() {
        assert_eq!(padded(0.0, 10.0, 0.1), -1.0..11.0);
        assert_eq!(padded(2.0, 2.0, 0.1), 1.0..3.0);
        assert_eq!(padded(f64::NAN, 1.0, 0.1), 0.0..1.0);
    }
}
