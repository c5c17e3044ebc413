//! The plots' data, pure (no egui): a recording's time series decimated to the pixel columns of
//! the visible window and simplified to half a pixel, so a software rasteriser draws few
//! segments and the curve looks the same.

use crate::sim::Recording;

/// The value, or NaN when it is not finite (plots leave NaN out).
pub fn finite(v: f64) -> f64 {
    if v.is_finite() { v } else { f64::NAN }
}

/// The visible range of a plot and its size, px: what a line needs to be drawn.
#[derive(Clone, Copy, Debug)]
pub struct Win {
    pub(crate) x0_ms: f64,
    pub(crate) x1_ms: f64,
    pub(crate) px: usize,
    /// Visible y span (plot units) and the frame's height, px (0 when unknown).
    pub(crate) y_span: f64,
    pub(crate) py: f64,
}

impl Win {
    /// The window of a plot showing `x0_ms..x1_ms` and a y span of `y_span` in a frame of
    /// `w_px × h_px`; nonsense bounds (a first frame's) give the whole recording at 1024 px.
    pub fn new(x0: f64, x1: f64, w_px: f64, y_span: f64, h_px: f64) -> Win {
        let (w, h) = (w_px, h_px);
        let (y_span, py) = if y_span.is_finite() && y_span > 0.0 && h.is_finite() && h >= 1.0 {
            (y_span, h)
        } else {
            (0.0, 0.0)
        };
        if x0.is_finite() && x1.is_finite() && x1 > x0 && w.is_finite() && w >= 1.0 {
            Win {
                x0_ms: x0,
                x1_ms: x1,
                px: w as usize,
                y_span,
                py,
            }
        } else {
            Win {
                x0_ms: f64::NEG_INFINITY,
                x1_ms: f64::INFINITY,
                px: 1024,
                y_span,
                py,
            }
        }
    }
}

/// Simplifies a polyline of increasing x to the fewest kept points such that every dropped
/// point lies within `tol_px` (vertically, with `sx`, `sy` px per unit) of the segment between
/// the kept points around it: the sleeve method, one pass. A flat or straight stretch becomes
/// one segment. First and last points stay; points with a non-increasing x are kept.
pub fn simplify(pts: &mut Vec<[f64; 2]>, sx: f64, sy: f64, tol_px: f64) {
    let n = pts.len();
    if n < 3 || !(sx > 0.0 && sy > 0.0 && sx.is_finite() && sy.is_finite()) {
        return;
    }
    let mut out = 1; // pts[..out] are kept; pts[out - 1] is the anchor
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    let mut i = 1;
    while i < n {
        let (a, p) = (pts[out - 1], pts[i]);
        let dx = (p[0] - a[0]) * sx;
        let dy = (p[1] - a[1]) * sy;
        if dx <= 0.0 {
            pts[out] = p;
            out += 1;
            (lo, hi) = (f64::NEG_INFINITY, f64::INFINITY);
            i += 1;
            continue;
        }
        let slope = dy / dx;
        if (slope < lo || slope > hi) && i > 1 && pts[i - 1] != a {
            // The chord to p would leave some earlier point behind: keep the previous point
            // and start again from it (p is looked at again from there).
            pts[out] = pts[i - 1];
            out += 1;
            (lo, hi) = (f64::NEG_INFINITY, f64::INFINITY);
            continue;
        }
        lo = lo.max((dy - tol_px) / dx);
        hi = hi.min((dy + tol_px) / dx);
        i += 1;
    }
    if pts[out - 1] != pts[n - 1] {
        pts[out] = pts[n - 1];
        out += 1;
    }
    pts.truncate(out);
}

/// there are more than two samples per pixel (the drawn curve is the same; a software
/// rasteriser pays for every segment). The whole recording is always given, so the plot's
/// automatic bounds see all of it; the columns are those of the visible range `w` (zoomed in,
/// more of them). Non-finite values are left out.
pub fn series(rec: &Recording, w: Win, f: impl Fn(usize) -> f64) -> Vec<[f64; 2]> {
    let n = rec.len();
    let (i0, i1, m) = (0, n, n);
    let full_ms = match (rec.t.first(), rec.t.last()) {
        (Some(a), Some(b)) => (b - a) * 1e3,
        _ => 0.0,
    };
    let vis_ms = w.x1_ms - w.x0_ms;
    let zoom = if vis_ms.is_finite() && vis_ms > 0.0 {
        (full_ms / vis_ms).max(1.0)
    } else {
        1.0
    };
    let cols = ((w.px.max(1) as f64 * zoom).min(n as f64) as usize).max(1);
    let mut pts = Vec::with_capacity(m.min(2 * cols + 2));
    if m <= 2 * cols {
        pts.extend((i0..i1).filter_map(|i| {
            let y = f(i);
            y.is_finite().then_some([rec.t[i] * 1e3, y])
        }));
    } else {
        for c in 0..cols {
            let (lo, hi) = (i0 + c * m / cols, i0 + (c + 1) * m / cols);
            let (mut imin, mut imax) = (None::<(usize, f64)>, None::<(usize, f64)>);
            for i in lo..hi {
                let y = f(i);
                if !y.is_finite() {
                    continue;
                }
                if imin.is_none_or(|(_, v)| y < v) {
                    imin = Some((i, y));
                }
                if imax.is_none_or(|(_, v)| y > v) {
                    imax = Some((i, y));
                }
            }
            let (Some(a), Some(b)) = (imin, imax) else {
                continue;
            };
            let (a, b) = if a.0 <= b.0 { (a, b) } else { (b, a) };
            pts.push([rec.t[a.0] * 1e3, a.1]);
            if b.0 != a.0 {
                pts.push([rec.t[b.0] * 1e3, b.1]);
            }
        }
    }
    // Simplified to half a pixel. The y scale is the larger of the visible one and the data's
    // own (the automatic bounds hold all the data, so this never coarsens the curve).
    let (lo, hi) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
            (a.min(q[1]), b.max(q[1]))
        });
    let py = if w.py > 0.0 { w.py } else { 100.0 };
    let sy_data = if hi > lo { py / (hi - lo) } else { 0.0 };
    let sy_vis = if w.y_span > 0.0 { py / w.y_span } else { 0.0 };
    let sx = w.px.max(1) as f64 * zoom / full_ms.max(1e-9);
    let sy = sy_data.max(sy_vis);
    if hi > lo {
        simplify(&mut pts, sx, sy, 0.5);
    } else if pts.len() > 2 {
        // A constant: two points.
        let last = pts[pts.len() - 1];
        pts.truncate(1);
        pts.push(last);
    }
    pts
}

/// The three grid step sizes of a time axis (fine, labelled, coarse), each 1, 2 or 5 × 10ⁿ ms,
/// the finest at least `base_ms` (egui_plot's smallest useful step): so the labels fall on
/// round milliseconds (every 50 ms over a half-step at ~470 px). Nonsense input gives
/// [1, 5, 10].
pub fn time_steps_ms(base_ms: f64) -> [f64; 3] {
    if !(base_ms.is_finite() && base_ms > 0.0) {
        return [1.0, 5.0, 10.0];
    }
    // The ladder 1, 2, 5, 10, 20, … as (mantissa index, exponent).
    const M: [f64; 3] = [1.0, 2.0, 5.0];
    let e = base_ms.log10().floor() as i32;
    let mut k = 3 * e; // ladder position: value M[k mod 3] · 10^(k div 3)
    let at = |k: i32| M[k.rem_euclid(3) as usize] * 10f64.powi(k.div_euclid(3));
    while at(k) < base_ms {
        k += 1;
    }
    [at(k), at(k + 2), at(k + 3)]
}

/// A time tick's label: the value in ms with as many decimals as the step needs ("150",
/// "12.5"); never "-0".
pub fn ms_label(value_ms: f64, step_ms: f64) -> String {
    if !value_ms.is_finite() {
        return String::new();
    }
    let decimals = if step_ms.is_finite() && step_ms > 0.0 {
        (-step_ms.log10().floor()).clamp(0.0, 6.0) as usize
    } else {
        0
    };
    let s = format!("{value_ms:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec_with(n: usize) -> Recording {
        Recording {
            t: (0..n).map(|i| i as f64 * 1e-3).collect(),
            ..Default::default()
        }
    }

    fn pts(p: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
        p
    }

    #[test]
    fn series_keeps_every_sample_when_there_is_room() {
        let rec = rec_with(100);
        let all = Win {
            x0_ms: f64::NEG_INFINITY,
            x1_ms: f64::INFINITY,
            px: 500,
            y_span: 0.0,
            py: 0.0,
        };
        let bumpy = |i: usize| {
            if i == 7 {
                f64::NAN
            } else {
                (i % 2) as f64 * 10.0
            }
        };
        let p = pts(series(&rec, all, bumpy));
        assert_eq!(p.len(), 99, "the NaN sample is left out, the rest kept");
        assert_eq!(p[7], [8.0, 0.0]);
        // A straight line is one segment, a constant two points.
        assert_eq!(pts(series(&rec, all, |i| 2.0 * i as f64)).len(), 2);
        assert_eq!(pts(series(&rec, all, |_| 3.0)), [[0.0, 3.0], [99.0, 3.0]]);
    }

    #[test]
    fn series_decimates_to_the_extremes_of_each_column() {
        let rec = rec_with(10_000);
        let y = |i: usize| match i {
            4321 => 50.0,
            8765 => -70.0,
            _ => (i as f64 * 0.01).sin(),
        };
        let w = Win {
            x0_ms: 0.0,
            x1_ms: 10_000.0,
            px: 200,
            y_span: 0.0,
            py: 0.0,
        };
        let p = pts(series(&rec, w, y));
        assert!(p.len() <= 400 && p.len() >= 4, "{}", p.len());
        assert!(p.contains(&[4321.0, 50.0]) && p.contains(&[8765.0, -70.0]));
        assert!(p.windows(2).all(|a| a[0][0] < a[1][0]), "in time order");
        // Zoomed in 100x: the visible part gets its own columns (here every sample), and the
        // whole recording is still given, so automatic bounds never shrink onto a part
        let zoom = Win {
            x0_ms: 4300.0,
            x1_ms: 4400.0,
            px: 200,
            y_span: 0.0,
            py: 0.0,
        };
        let z = pts(series(&rec, zoom, y));
        // (the spike keeps its neighbours: it is drawn as the one-sample peak it is)
        for i in [4320usize, 4321, 4322] {
            assert!(
                z.contains(&[i as f64, y(i)]),
                "sample {i} of the zoomed view"
            );
        }
        // A first frame's bounds may be anything: the curve still spans the recording.
        let odd = Win {
            x0_ms: 0.0,
            x1_ms: 1.0,
            px: 200,
            y_span: 1e-6,
            py: 200.0,
        };
        let o = pts(series(&rec, odd, y));
        assert_eq!((o[0][0], o[o.len() - 1][0]), (0.0, 9999.0));
    }

    #[test]
    fn simplified_curves_stay_within_half_a_pixel() {
        let (sx, sy) = (0.3, 40.0);
        let orig: Vec<[f64; 2]> = (0..2000)
            .map(|i| {
                let x = i as f64;
                [x, (x * 0.01).sin() + 0.2 * (x * 0.05).cos()]
            })
            .collect();
        let mut s = orig.clone();
        simplify(&mut s, sx, sy, 0.5);
        assert!(s.len() < orig.len() / 4, "{} of {}", s.len(), orig.len());
        assert_eq!((s[0], s[s.len() - 1]), (orig[0], orig[1999]));
        // Every original point is near the simplified polyline (in px).
        let mut k = 0;
        for p in &orig {
            while k + 1 < s.len() - 1 && s[k + 1][0] <= p[0] {
                k += 1;
            }
            let (a, b) = (s[k], s[k + 1]);
            let t = ((p[0] - a[0]) / (b[0] - a[0])).clamp(0.0, 1.0);
            let y = a[1] + t * (b[1] - a[1]);
            assert!(
                ((y - p[1]) * sy).abs() <= 0.5 + 1e-9,
                "at x = {}: {} px",
                p[0],
                (y - p[1]) * sy
            );
        }
    }

    #[test]
    fn time_steps_are_round_milliseconds_above_the_base_step() {
        assert_eq!(time_steps_ms(7.2), [10.0, 50.0, 100.0]);
        assert_eq!(time_steps_ms(10.0), [10.0, 50.0, 100.0]);
        assert_eq!(time_steps_ms(11.0), [20.0, 100.0, 200.0]);
        assert_eq!(time_steps_ms(0.3), [0.5, 2.0, 5.0]);
        for base in [1e-3, 0.07, 1.0, 3.3, 42.0, 999.0] {
            let s = time_steps_ms(base);
            assert!(s[0] >= base && s[0] < 2.5 * base, "{base}: {s:?}");
            assert!(s[0] < s[1] && s[1] < s[2], "{base}: {s:?}");
        }
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(time_steps_ms(bad), [1.0, 5.0, 10.0]);
        }
    }

    #[test]
    fn ms_labels_have_the_step_s_decimals_and_no_minus_zero() {
        assert_eq!(ms_label(150.0, 50.0), "150");
        assert_eq!(ms_label(12.5, 0.5), "12.5");
        assert_eq!(ms_label(-0.0001, 10.0), "0");
        assert_eq!(ms_label(-20.0, 10.0), "-20");
        assert_eq!(ms_label(f64::NAN, 10.0), "");
    }
}
