//! The figures drawn on the CPU: membership functions (Figs. 5–6), the transfer surface
//! (Fig. 7) and the small-disturbance boundary.

use super::raster::*;
use super::{PLOT_SIZE, SURFACE_SIZE};
use halfstep::fuzzy::Variable;
use image::{Rgba, RgbaImage};

/// Figs. 5–6: a variable's membership functions as curves over its range.
pub(super) fn plot_mfs(v: &Variable) -> RgbaImage {
    let (w, h) = PLOT_SIZE;
    let mut img = RgbaImage::from_pixel(w, h, Rgba([255, 255, 255, 255]));
    let ax = Axes {
        left: 90.0,
        top: 30.0,
        right: f64::from(w) - 30.0,
        bottom: f64::from(h) - 60.0,
        x: v.range,
        y: [0.0, 1.05],
    };
    ax.draw(&mut img, &ticks(v.range), &[0.0, 0.5, 1.0], &[0.5, 1.0]);
    let n = (ax.right - ax.left).ceil() as usize * 2;
    for (k, mf) in v.mfs.iter().enumerate() {
        let c = SERIES[k % SERIES.len()];
        let pts: Vec<[f64; 2]> = (0..=n)
            .map(|i| {
                let x = v.range[0] + (v.range[1] - v.range[0]) * i as f64 / n as f64;
                ax.px(x, mf.eval(x).clamp(0.0, 1.0))
            })
            .collect();
        for s in pts.windows(2) {
            line(&mut img, s[0], s[1], 3.0, c);
        }
    }
    img
}

/// A perceptual colour map (viridis, 9 stops), `t` in 0..1.
pub(super) fn colormap(t: f64) -> Rgb {
    const STOPS: [Rgb; 9] = [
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

/// Bilinear sample of `z[j * nx + i]` at fractional grid coordinates.
pub(super) fn bilinear(z: &[f64], nx: usize, ny: usize, fx: f64, fy: f64) -> f64 {
    let fx = fx.clamp(0.0, (nx - 1) as f64);
    let fy = fy.clamp(0.0, (ny - 1) as f64);
    let (i, j) = (
        (fx.floor() as usize).min(nx.saturating_sub(2)),
        (fy.floor() as usize).min(ny.saturating_sub(2)),
    );
    let (u, v) = (fx - i as f64, fy - j as f64);
    let at = |i: usize, j: usize| z[j.min(ny - 1) * nx + i.min(nx - 1)];
    (at(i, j) * (1.0 - u) + at(i + 1, j) * u) * (1.0 - v)
        + (at(i, j + 1) * (1.0 - u) + at(i + 1, j + 1) * u) * v
}

/// Fig. 7: the transfer surface as a heat map with a colour bar and the zero contour.
pub(super) fn plot_surface(xs: &[f64], ys: &[f64], z: &[f64]) -> RgbaImage {
    let (w, h) = SURFACE_SIZE;
    let mut img = RgbaImage::from_pixel(w, h, Rgba([255, 255, 255, 255]));
    let (nx, ny) = (xs.len(), ys.len());
    if nx < 2 || ny < 2 || z.len() != nx * ny {
        return img;
    }
    let xr = [xs[0], xs[nx - 1]];
    let yr = [ys[0], ys[ny - 1]];
    let zmin = z.iter().copied().fold(f64::INFINITY, f64::min);
    let zmax = z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let zr = if zmax > zmin {
        [zmin, zmax]
    } else {
        [zmin - 1.0, zmin + 1.0]
    };
    let ax = Axes {
        left: 100.0,
        top: 30.0,
        right: 100.0 + f64::from(h) - 100.0,
        bottom: f64::from(h) - 70.0,
        x: xr,
        y: yr,
    };
    let (l, t, r, b) = (
        ax.left as i64,
        ax.top as i64,
        ax.right as i64,
        ax.bottom as i64,
    );
    let mut field = vec![0.0; ((r - l) * (b - t)) as usize];
    for py in t..b {
        for px in l..r {
            let fx = (px as f64 + 0.5 - ax.left) / (ax.right - ax.left) * (nx - 1) as f64;
            let fy = (ax.bottom - (py as f64 + 0.5)) / (ax.bottom - ax.top) * (ny - 1) as f64;
            let v = bilinear(z, nx, ny, fx, fy);
            field[((py - t) * (r - l) + (px - l)) as usize] = v;
            blend(
                &mut img,
                px,
                py,
                colormap((v - zr[0]) / (zr[1] - zr[0])),
                1.0,
            );
        }
    }
    // Zero contour: pixels whose right or lower neighbour has the other sign.
    if zr[0] < 0.0 && zr[1] > 0.0 {
        let fw = (r - l) as usize;
        let fh = (b - t) as usize;
        for y in 0..fh {
            for x in 0..fw {
                let v = field[y * fw + x];
                let right = (x + 1 < fw).then(|| field[y * fw + x + 1]);
                let down = (y + 1 < fh).then(|| field[(y + 1) * fw + x]);
                if [right, down]
                    .into_iter()
                    .flatten()
                    .any(|u| (u > 0.0) != (v > 0.0))
                {
                    fill_rect(
                        &mut img,
                        l + x as i64,
                        t + y as i64,
                        l + x as i64 + 2,
                        t + y as i64 + 2,
                        BLACK,
                    );
                }
            }
        }
    }
    ax.draw(&mut img, &ticks(xr), &ticks(yr), &[]);
    // Colour bar.
    let cb = Axes {
        left: ax.right + 40.0,
        top: ax.top,
        right: ax.right + 70.0,
        bottom: ax.bottom,
        x: [0.0, 1.0],
        y: zr,
    };
    for py in cb.top as i64..cb.bottom as i64 {
        let tt = (cb.bottom - (py as f64 + 0.5)) / (cb.bottom - cb.top);
        fill_rect(
            &mut img,
            cb.left as i64,
            py,
            cb.right as i64,
            py + 1,
            colormap(tt),
        );
    }
    let (cl, ct, cr, cbm) = (cb.left, cb.top, cb.right, cb.bottom);
    for (p, q) in [
        ([cl, ct], [cr, ct]),
        ([cr, ct], [cr, cbm]),
        ([cr, cbm], [cl, cbm]),
        ([cl, cbm], [cl, ct]),
    ] {
        line(&mut img, p, q, 1.5, BLACK);
    }
    for v in ticks(zr) {
        let p = cb.px(1.0, v);
        line(&mut img, p, [p[0] + 8.0, p[1]], 1.5, BLACK);
        text(
            &mut img,
            p[0] as i64 + 14,
            p[1].round() as i64 - 5 * FONT_SCALE / 2,
            &tick_label(v),
            BLACK,
        );
    }
    img
}

/// One boundary panel's size, px, and the legend strip under the four.
pub(super) const BOUNDARY_PANEL: (u32, u32) = (720, 500);
pub(super) const BOUNDARY_LEGEND: u32 = 140;

/// The smallest of 1, 2, 4, 6, 8 × 10^k at or above `v` (1 for non-positive or non-finite
/// `v`): a range whose quarters are short tick labels.
pub(super) fn nice_ceil(v: f64) -> f64 {
    if !(v.is_finite() && v > 0.0) {
        return 1.0;
    }
    let e = 10f64.powf(v.log10().floor());
    [1.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        .into_iter()
        .map(|m| m * e)
        .find(|&c| c >= v * (1.0 - 1e-12))
        .unwrap_or(10.0 * e)
}

/// A sign as text: `+` or `-`.
pub(super) fn sign_text(v: f64) -> &'static str {
    if v < 0.0 { "-" } else { "+" }
}

/// The boundary figure: for each sign pattern (a panel titled with the signs of joints 9, 15,
/// 16, 22) the final perturbed-joint error norm (deg) over the amplitude (deg), one line per
/// controller; filled discs: small (balance kept, error diminishing), rings: balance kept but
/// not small, crosses: balance lost (drawn at the panel's top when off the scale); the largest
/// balance-kept amplitude a solid vertical line, the largest small one a dashed line, in the
/// controller's colour. A legend under the panels.
pub(super) fn plot_boundary(b: &halfstep::boundary::Boundary) -> RgbaImage {
    let (pw, ph) = BOUNDARY_PANEL;
    let (w, h) = (2 * pw, 2 * ph + BOUNDARY_LEGEND);
    let mut img = RgbaImage::from_pixel(w, h, Rgba([255, 255, 255, 255]));
    let amp_max = b
        .amplitudes_deg
        .iter()
        .copied()
        .filter(|a| a.is_finite())
        .fold(0.0_f64, f64::max);
    let xr = [0.0, if amp_max > 0.0 { amp_max } else { 1.0 }];
    let colour = |k: usize| SERIES[k % SERIES.len()];
    for (pi, pat) in b.patterns.iter().enumerate() {
        let (ox, oy) = (
            f64::from((pi as u32 % 2) * pw),
            f64::from((pi as u32 / 2) * ph),
        );
        // The y scale holds every balance-kept run's error; lost runs beyond it are drawn on
        // the top edge.
        let kept_max = pat
            .curves
            .iter()
            .flat_map(|c| &c.points)
            .filter(|p| p.balance_kept && p.final_error_deg.is_finite())
            .map(|p| p.final_error_deg)
            .fold(0.0_f64, f64::max);
        let yr = [0.0, nice_ceil(kept_max * 1.1)];
        let ax = Axes {
            left: ox + 90.0,
            top: oy + 60.0,
            right: ox + f64::from(pw) - 30.0,
            bottom: oy + f64::from(ph) - 70.0,
            x: xr,
            y: yr,
        };
        let title = format!(
            "SIGNS OF JOINTS 9,15,16,22: {} {} {} {}",
            sign_text(pat.signs[0]),
            sign_text(pat.signs[1]),
            sign_text(pat.signs[2]),
            sign_text(pat.signs[3])
        );
        text(&mut img, ax.left as i64, oy as i64 + 8, &title, BLACK);
        text(
            &mut img,
            ax.left as i64 - 70,
            ax.top as i64 - 28,
            "FINAL PERTURBED ERROR NORM (DEG)",
            BLACK,
        );
        let xl = "AMPLITUDE (DEG)";
        text(
            &mut img,
            ((ax.left + ax.right) / 2.0) as i64 - text_width(xl) / 2,
            ax.bottom as i64 + 40,
            xl,
            BLACK,
        );
        let yt = ticks(yr);
        ax.draw(&mut img, &ticks(xr), &yt, &yt[1..]);
        let clamp_y = |v: f64| {
            if v.is_finite() {
                v.clamp(yr[0], yr[1])
            } else {
                yr[1]
            }
        };
        for (k, c) in pat.curves.iter().enumerate() {
            let col = colour(k);
            // Largest amplitudes: balance kept (solid) and small (dashed), offset by a pixel
            // per controller so equal ones stay visible side by side.
            let off = k as f64 * 2.0 - 3.0;
            if let Some(a) = c.balance_deg {
                let x = ax.px(a, 0.0)[0] + off;
                line(&mut img, [x, ax.top], [x, ax.bottom], 1.5, col);
            }
            if let Some(a) = c.small_deg {
                let x = ax.px(a, 0.0)[0] + off;
                dashed(&mut img, [x, ax.top], [x, ax.bottom], col);
            }
            // The curve through the balance-kept runs up to the first loss.
            let kept: Vec<[f64; 2]> = c
                .points
                .iter()
                .take_while(|p| p.balance_kept)
                .filter(|p| p.final_error_deg.is_finite())
                .map(|p| ax.px(p.amplitude_deg, clamp_y(p.final_error_deg)))
                .collect();
            for s in kept.windows(2) {
                line(&mut img, s[0], s[1], 2.0, col);
            }
            for p in &c.points {
                let q = ax.px(p.amplitude_deg, clamp_y(p.final_error_deg));
                point_marker(&mut img, q, p.balance_kept, p.small, col);
            }
        }
    }
    boundary_legend(&mut img, b, f64::from(2 * ph) + 16.0);
    img
}

/// The boundary figure's legend strip from pixel row `y0`: the controllers' colours, the markers
/// and the vertical lines.
fn boundary_legend(img: &mut RgbaImage, b: &halfstep::boundary::Boundary, y0: f64) {
    let x0 = 20.0;
    for (k, c) in b
        .patterns
        .first()
        .map(|p| p.curves.as_slice())
        .unwrap_or(&[])
        .iter()
        .enumerate()
    {
        let y = y0 + k as f64 * 28.0;
        line(
            img,
            [x0, y + 7.0],
            [x0 + 40.0, y + 7.0],
            3.0,
            SERIES[k % SERIES.len()],
        );
        text(img, x0 as i64 + 52, y as i64, c.controller, BLACK);
    }
    let x1 = x0 + 300.0;
    let marks: [(&str, bool, bool); 3] = [
        ("SMALL: BALANCE KEPT, ERROR DIMINISHING", true, true),
        ("BALANCE KEPT, ERROR NOT DIMINISHING", true, false),
        ("BALANCE LOST (AT THE TOP WHEN OFF SCALE)", false, false),
    ];
    for (k, (label, kept, small)) in marks.into_iter().enumerate() {
        let y = y0 + k as f64 * 28.0;
        point_marker(img, [x1 + 20.0, y + 7.0], kept, small, BLACK);
        text(img, x1 as i64 + 52, y as i64, label, BLACK);
    }
    let x2 = x1 + 560.0;
    line(
        img,
        [x2 + 20.0, y0 - 4.0],
        [x2 + 20.0, y0 + 18.0],
        1.5,
        BLACK,
    );
    text(
        img,
        x2 as i64 + 40,
        y0 as i64,
        "LARGEST BALANCE-KEPT AMPLITUDE",
        BLACK,
    );
    dashed(img, [x2 + 20.0, y0 + 24.0], [x2 + 20.0, y0 + 46.0], BLACK);
    text(
        img,
        x2 as i64 + 40,
        y0 as i64 + 28,
        "LARGEST SMALL AMPLITUDE",
        BLACK,
    );
}

/// A run's marker at pixel `q`: a filled disc when small, a ring when balance is kept but the
/// error does not diminish, a cross when balance is lost.
pub(super) fn point_marker(img: &mut RgbaImage, q: [f64; 2], kept: bool, small: bool, c: Rgb) {
    const R: f64 = 5.0;
    if !kept {
        line(img, [q[0] - R, q[1] - R], [q[0] + R, q[1] + R], 2.0, c);
        line(img, [q[0] - R, q[1] + R], [q[0] + R, q[1] - R], 2.0, c);
    } else if small {
        line(img, q, q, 2.0 * R, c);
    } else {
        let n = 16;
        for k in 0..n {
            let t = |k: usize| k as f64 / n as f64 * std::f64::consts::TAU;
            let p = |t: f64| [q[0] + R * t.cos(), q[1] + R * t.sin()];
            line(img, p(t(k)), p(t(k + 1)), 1.5, c);
        }
    }
}
