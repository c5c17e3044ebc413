//! CPU raster primitives of the figures: colours, lines, a bundled bitmap font, axes with
//! ticks (no system fonts on a fresh machine).

use image::RgbaImage;

pub(super) type Rgb = [u8; 3];

pub(super) const BLACK: Rgb = [20, 20, 20];
pub(super) const WHITE: Rgb = [255, 255, 255];
pub(super) const GRID: Rgb = [215, 215, 215];
pub(super) const SERIES: [Rgb; 8] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [23, 190, 207],
];

pub(super) fn blend(img: &mut RgbaImage, x: i64, y: i64, c: Rgb, a: f64) {
    if x < 0 || y < 0 || x >= i64::from(img.width()) || y >= i64::from(img.height()) || a <= 0.0 {
        return;
    }
    let p = img.get_pixel_mut(x as u32, y as u32);
    let a = a.min(1.0);
    for (dst, &src) in p.0.iter_mut().zip(c.iter()).take(3) {
        *dst = (f64::from(*dst) * (1.0 - a) + f64::from(src) * a).round() as u8;
    }
    p.0[3] = 255;
}

/// An anti-aliased thick segment (pixel centres at `i + 0.5`).
pub(super) fn line(img: &mut RgbaImage, a: [f64; 2], b: [f64; 2], width: f64, c: Rgb) {
    let r = 0.5 * width;
    let (x0, x1) = (a[0].min(b[0]) - r - 1.0, a[0].max(b[0]) + r + 1.0);
    let (y0, y1) = (a[1].min(b[1]) - r - 1.0, a[1].max(b[1]) + r + 1.0);
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    for y in y0.floor() as i64..=y1.ceil() as i64 {
        for x in x0.floor() as i64..=x1.ceil() as i64 {
            let p = [x as f64 + 0.5, y as f64 + 0.5];
            let t = if l2 > 0.0 {
                (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d = (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy);
            blend(img, x, y, c, (r + 0.5 - d).clamp(0.0, 1.0));
        }
    }
}

pub(super) fn fill_rect(img: &mut RgbaImage, x0: i64, y0: i64, x1: i64, y1: i64, c: Rgb) {
    for y in y0..y1 {
        for x in x0..x1 {
            blend(img, x, y, c, 1.0);
        }
    }
}

/// A 3×5 bitmap font for tick labels, axis labels and legends: digits, upper-case letters
/// (lower case is drawn upper case) and `- . + ( ) _ : , / = °`; other characters are blanks.
pub(super) fn glyph(ch: char) -> Option<[u8; 5]> {
    Some(match ch.to_ascii_uppercase() {
        'A' => [0b010, 0b101, 0b111, 0b101, 0b101],
        'B' => [0b110, 0b101, 0b110, 0b101, 0b110],
        'C' => [0b011, 0b100, 0b100, 0b100, 0b011],
        'D' => [0b110, 0b101, 0b101, 0b101, 0b110],
        'E' => [0b111, 0b100, 0b110, 0b100, 0b111],
        'F' => [0b111, 0b100, 0b110, 0b100, 0b100],
        'G' => [0b011, 0b100, 0b101, 0b101, 0b011],
        'H' => [0b101, 0b101, 0b111, 0b101, 0b101],
        'I' => [0b111, 0b010, 0b010, 0b010, 0b111],
        'J' => [0b001, 0b001, 0b001, 0b101, 0b010],
        'K' => [0b101, 0b101, 0b110, 0b101, 0b101],
        'L' => [0b100, 0b100, 0b100, 0b100, 0b111],
        'M' => [0b101, 0b111, 0b111, 0b101, 0b101],
        'N' => [0b110, 0b101, 0b101, 0b101, 0b101],
        'O' => [0b010, 0b101, 0b101, 0b101, 0b010],
        'P' => [0b110, 0b101, 0b110, 0b100, 0b100],
        'Q' => [0b010, 0b101, 0b101, 0b110, 0b011],
        'R' => [0b110, 0b101, 0b110, 0b101, 0b101],
        'S' => [0b011, 0b100, 0b010, 0b001, 0b110],
        'T' => [0b111, 0b010, 0b010, 0b010, 0b010],
        'U' => [0b101, 0b101, 0b101, 0b101, 0b111],
        'V' => [0b101, 0b101, 0b101, 0b101, 0b010],
        'W' => [0b101, 0b101, 0b111, 0b111, 0b101],
        'X' => [0b101, 0b101, 0b010, 0b101, 0b101],
        'Y' => [0b101, 0b101, 0b010, 0b010, 0b010],
        'Z' => [0b111, 0b001, 0b010, 0b100, 0b111],
        '+' => [0b000, 0b010, 0b111, 0b010, 0b000],
        '(' => [0b001, 0b010, 0b010, 0b010, 0b001],
        ')' => [0b100, 0b010, 0b010, 0b010, 0b100],
        '_' => [0b000, 0b000, 0b000, 0b000, 0b111],
        ':' => [0b000, 0b010, 0b000, 0b010, 0b000],
        ',' => [0b000, 0b000, 0b000, 0b010, 0b100],
        '/' => [0b001, 0b001, 0b010, 0b100, 0b100],
        '=' => [0b000, 0b111, 0b000, 0b111, 0b000],
        '°' => [0b010, 0b101, 0b010, 0b000, 0b000],
        '0' => [0b111, 0b101, 0b101, 0b101, 0b111],
        '1' => [0b010, 0b110, 0b010, 0b010, 0b111],
        '2' => [0b111, 0b001, 0b111, 0b100, 0b111],
        '3' => [0b111, 0b001, 0b111, 0b001, 0b111],
        '4' => [0b101, 0b101, 0b111, 0b001, 0b001],
        '5' => [0b111, 0b100, 0b111, 0b001, 0b111],
        '6' => [0b111, 0b100, 0b111, 0b101, 0b111],
        '7' => [0b111, 0b001, 0b010, 0b010, 0b010],
        '8' => [0b111, 0b101, 0b111, 0b101, 0b111],
        '9' => [0b111, 0b101, 0b111, 0b001, 0b111],
        '-' => [0b000, 0b000, 0b111, 0b000, 0b000],
        '.' => [0b000, 0b000, 0b000, 0b000, 0b010],
        _ => return None,
    })
}

pub(super) const FONT_SCALE: i64 = 3;

pub(super) fn text_width(s: &str) -> i64 {
    s.chars().count() as i64 * 4 * FONT_SCALE - FONT_SCALE
}

/// Draws `s` with its top-left corner at `(x, y)`.
pub(super) fn text(img: &mut RgbaImage, x: i64, y: i64, s: &str, c: Rgb) {
    for (k, ch) in s.chars().enumerate() {
        let Some(g) = glyph(ch) else { continue };
        let gx = x + k as i64 * 4 * FONT_SCALE;
        for (row, bits) in g.iter().enumerate() {
            for col in 0..3 {
                if bits & (0b100 >> col) != 0 {
                    let px = gx + col * FONT_SCALE;
                    let py = y + row as i64 * FONT_SCALE;
                    fill_rect(img, px, py, px + FONT_SCALE, py + FONT_SCALE, c);
                }
            }
        }
    }
}

/// A short label of a tick value.
pub(super) fn tick_label(v: f64) -> String {
    let v = if v.abs() < 1e-12 { 0.0 } else { v };
    let a = v.abs();
    let s = if a >= 100.0 || a == a.round() {
        format!("{v:.0}")
    } else if a >= 1.0 {
        format!("{v:.1}")
    } else if a >= 0.01 {
        format!("{v:.2}")
    } else {
        format!("{v:.4}")
    };
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A plot area in pixels and the data ranges it shows.
pub(super) struct Axes {
    pub(super) left: f64,
    pub(super) top: f64,
    pub(super) right: f64,
    pub(super) bottom: f64,
    pub(super) x: [f64; 2],
    pub(super) y: [f64; 2],
}

impl Axes {
    pub(super) fn px(&self, x: f64, y: f64) -> [f64; 2] {
        [
            self.left + (x - self.x[0]) / (self.x[1] - self.x[0]) * (self.right - self.left),
            self.bottom - (y - self.y[0]) / (self.y[1] - self.y[0]) * (self.bottom - self.top),
        ]
    }

    /// Frame, ticks with labels at `xt` / `yt`, and light grid lines at `grid_y`.
    pub(super) fn draw(&self, img: &mut RgbaImage, xt: &[f64], yt: &[f64], grid_y: &[f64]) {
        for &g in grid_y {
            let (a, b) = (self.px(self.x[0], g), self.px(self.x[1], g));
            dashed(img, a, b, GRID);
        }
        let (l, t, r, b) = (self.left, self.top, self.right, self.bottom);
        for (p, q) in [
            ([l, t], [r, t]),
            ([r, t], [r, b]),
            ([r, b], [l, b]),
            ([l, b], [l, t]),
        ] {
            line(img, p, q, 1.5, BLACK);
        }
        for &v in xt {
            let p = self.px(v, self.y[0]);
            line(img, p, [p[0], p[1] + 8.0], 1.5, BLACK);
            let s = tick_label(v);
            text(
                img,
                p[0].round() as i64 - text_width(&s) / 2,
                p[1] as i64 + 14,
                &s,
                BLACK,
            );
        }
        for &v in yt {
            let p = self.px(self.x[0], v);
            line(img, [p[0] - 8.0, p[1]], p, 1.5, BLACK);
            let s = tick_label(v);
            text(
                img,
                p[0] as i64 - 14 - text_width(&s),
                p[1].round() as i64 - 5 * FONT_SCALE / 2,
                &s,
                BLACK,
            );
        }
    }
}

pub(super) fn dashed(img: &mut RgbaImage, a: [f64; 2], b: [f64; 2], c: Rgb) {
    let len = (b[0] - a[0]).hypot(b[1] - a[1]);
    let n = (len / 12.0).ceil().max(1.0) as usize;
    for k in 0..n {
        let t0 = k as f64 / n as f64;
        let t1 = (k as f64 + 0.6) / n as f64;
        let p = |t: f64| [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        line(img, p(t0), p(t1), 1.0, c);
    }
}

/// Five "nice" ticks over a range, including the ends.
pub(super) fn ticks(r: [f64; 2]) -> Vec<f64> {
    (0..=4)
        .map(|k| r[0] + (r[1] - r[0]) * k as f64 / 4.0)
        .collect()
}
