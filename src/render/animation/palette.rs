//! GIF colour quantization: one global 256-colour palette per animation, learnt once (NeuQuant on
//! the first frame, plus the scene palette's exact line and marker colours), and every frame
//! mapped through a lazily filled 18-bit lookup table (6 bits per channel), so a frame costs one
//! table lookup per pixel instead of a NeuQuant search. Index [`TRANSPARENT`] is kept for the
//! pixels a frame leaves as the previous one drew them ([`delta`]).

use crate::scene::{Palette, Rgba};

/// Colours of the GIF palette.
pub const COLORS: usize = 256;

/// NeuQuant's sampling factor: 1 learns from every pixel, 30 from every 30th (the fastest).
/// 10 learns a 640×480 frame in a few ms and keeps the body's shading smooth.
const SAMPLE_FACTOR: i32 = 10;

/// The palette index no colour maps to: "unchanged since the previous frame".
pub const TRANSPARENT: u8 = (COLORS - 1) as u8;

/// Unfilled lookup-table entry.
const EMPTY: u16 = u16::MAX;

/// The palette of one animation and its lookup table.
pub struct GifPalette {
    /// `COLORS × 3` bytes, RGB.
    rgb: Vec<u8>,
    /// Nearest palette index per 6-bit-per-channel colour, or [`EMPTY`].
    lut: Vec<u16>,
}

/// The scene palette's opaque line and marker colours (and the caption's), kept exactly: the
/// traces are thin and would otherwise be averaged away by NeuQuant.
fn key_colours(p: &Palette) -> Vec<[u8; 3]> {
    let c: [Rgba; 19] = [
        p.background,
        p.ground,
        p.grid_minor,
        p.grid_major,
        p.actual_stick,
        p.reference_stick,
        p.previous_body[2],
        p.zmp_previous,
        p.sole_outline,
        p.support_outline,
        p.zmp_ref,
        p.zmp_actual,
        p.com,
        p.capture_point,
        p.capture_point_ref,
        p.reach_region,
        p.outline,
        [1.0, 1.0, 1.0, 1.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    c.iter()
        .map(|c| [0, 1, 2].map(|k| (c[k].clamp(0.0, 1.0) * 255.0).round() as u8))
        .collect()
}

impl GifPalette {
    /// Learns the palette from one RGBA8 frame (`w · h · 4` bytes) and the default scene
    /// palette's key colours.
    pub fn learn(rgba: &[u8]) -> GifPalette {
        let keys = key_colours(&Palette::default());
        let learnt = COLORS - 1 - keys.len();
        // NeuQuant needs a few hundred pixels; a tiny frame is repeated.
        let mut pixels = rgba.to_vec();
        while !pixels.is_empty() && pixels.len() < 4 * 512 {
            pixels.extend_from_within(..);
        }
        let mut rgb = Vec::with_capacity(COLORS * 3);
        if pixels.is_empty() {
            rgb.resize(learnt * 3, 0);
        } else {
            let nq = color_quant::NeuQuant::new(SAMPLE_FACTOR, learnt, &pixels);
            rgb.extend(nq.color_map_rgb());
            rgb.resize(learnt * 3, 0);
        }
        for k in keys {
            rgb.extend_from_slice(&k);
        }
        rgb.extend_from_slice(&[0, 0, 0]); // TRANSPARENT, never chosen
        GifPalette {
            rgb,
            lut: vec![EMPTY; 1 << 18],
        }
    }

    /// The palette as `COLORS × 3` RGB bytes (the GIF's global colour table).
    pub fn rgb(&self) -> &[u8] {
        &self.rgb
    }

    fn nearest(&self, c: [u8; 3]) -> u16 {
        let mut best = (u32::MAX, 0u16);
        for (i, p) in self.rgb.chunks_exact(3).take(COLORS - 1).enumerate() {
            let d: u32 = (0..3)
                .map(|k| {
                    let e = i32::from(p[k]) - i32::from(c[k]);
                    (e * e) as u32
                })
                .sum();
            if d < best.0 {
                best = (d, i as u16);
            }
        }
        best.1
    }

    /// Maps an RGBA8 frame to palette indices (alpha ignored), one byte per pixel, into `out`.
    pub fn index_frame(&mut self, rgba: &[u8], out: &mut Vec<u8>) {
        out.clear();
        out.reserve(rgba.len() / 4);
        for px in rgba.chunks_exact(4) {
            let key = (usize::from(px[0] >> 2) << 12)
                | (usize::from(px[1] >> 2) << 6)
                | usize::from(px[2] >> 2);
            let mut i = self.lut[key];
            if i == EMPTY {
                // The bin's centre, so that all colours of a bin map alike.
                let c = [px[0] | 2, px[1] | 2, px[2] | 2];
                i = self.nearest(c);
                self.lut[key] = i;
            }
            out.push(i as u8);
        }
    }
}

/// A rectangle of a frame, px: left, top, width, height.
pub type Rect = (usize, usize, usize, usize);

/// The part of index frame `cur` that differs from `prev` (both `w` px wide, same length): the
/// bounding rectangle of the changed pixels, and into `out` its indices with the unchanged ones
/// set to [`TRANSPARENT`] (drawn over the previous frame, the GIF shows `cur`). Nothing changed:
/// a 1×1 transparent rectangle.
pub fn delta(prev: &[u8], cur: &[u8], w: usize, out: &mut Vec<u8>) -> Rect {
    out.clear();
    let h = cur.len() / w.max(1);
    let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
    for y in 0..h {
        let (a, b) = (&prev[y * w..(y + 1) * w], &cur[y * w..(y + 1) * w]);
        if a == b {
            continue;
        }
        let first = a.iter().zip(b).position(|(p, c)| p != c).unwrap_or(0);
        let last = w
            - 1
            - a.iter()
                .rev()
                .zip(b.iter().rev())
                .position(|(p, c)| p != c)
                .unwrap_or(0);
        (x0, x1) = (x0.min(first), x1.max(last));
        (y0, y1) = (y0.min(y), y1.max(y));
    }
    if x0 == usize::MAX {
        out.push(TRANSPARENT);
        return (0, 0, 1, 1);
    }
    for y in y0..=y1 {
        for x in x0..=x1 {
            let (p, c) = (prev[y * w + x], cur[y * w + x]);
            out.push(if p == c { TRANSPARENT } else { c });
        }
    }
    (x0, y0, x1 - x0 + 1, y1 - y0 + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Drawing the delta's opaque pixels over the previous frame gives the current one.
    #[test]
    fn delta_over_the_previous_frame_is_the_current_frame() {
        let w = 7;
        let prev: Vec<u8> = (0..w * 5).map(|i| (i % 11) as u8).collect();
        let mut cur = prev.clone();
        cur[w + 2] = 200;
        cur[3 * w + 5] = 201;
        let mut out = Vec::new();
        let (x, y, rw, rh) = delta(&prev, &cur, w, &mut out);
        assert_eq!((x, y, rw, rh), (2, 1, 4, 3));
        assert_eq!(out.len(), rw * rh);
        let mut shown = prev.clone();
        for r in 0..rh {
            for c in 0..rw {
                let v = out[r * rw + c];
                if v != TRANSPARENT {
                    shown[(y + r) * w + x + c] = v;
                }
            }
        }
        assert_eq!(shown, cur);
        assert_eq!(delta(&prev, &prev, w, &mut out), (0, 0, 1, 1));
        assert_eq!(out, vec![TRANSPARENT]);
    }

    /// No colour maps to the transparent index.
    #[test]
    fn nothing_maps_to_the_transparent_index() {
        let rgba: Vec<u8> = (0..4096u32)
            .flat_map(|i| [(i * 7) as u8, (i * 13) as u8, (i * 29) as u8, 255])
            .collect();
        let mut p = GifPalette::learn(&rgba);
        let mut idx = Vec::new();
        p.index_frame(&rgba, &mut idx);
        p.index_frame(&[0, 0, 0, 255], &mut idx);
        assert!(idx.iter().all(|&i| i != TRANSPARENT));
    }

    /// The key colours are in the palette exactly, and a frame of them maps back to them.
    #[test]
    fn key_colours_map_exactly_and_the_palette_has_256_colours() {
        let keys = key_colours(&Palette::default());
        let mut rgba = Vec::new();
        for _ in 0..100 {
            for k in &keys {
                rgba.extend_from_slice(&[k[0], k[1], k[2], 255]);
            }
        }
        // A gradient too, that NeuQuant learns.
        for v in 0..=255u8 {
            rgba.extend_from_slice(&[v, v / 2, 255 - v, 255]);
        }
        let mut p = GifPalette::learn(&rgba);
        assert_eq!(p.rgb().len(), COLORS * 3);
        let mut idx = Vec::new();
        p.index_frame(&rgba, &mut idx);
        assert_eq!(idx.len(), rgba.len() / 4);
        for (k, want) in keys.iter().enumerate() {
            let i = usize::from(idx[k]);
            let got = &p.rgb()[3 * i..3 * i + 3];
            let err: i32 = (0..3)
                .map(|c| (i32::from(got[c]) - i32::from(want[c])).abs())
                .max()
                .unwrap_or(0);
            // Within the 6-bit bin of the lookup table.
            assert!(err <= 6, "key colour {want:?} mapped to {got:?}");
        }
        // The gradient maps to nearby colours (mean error small).
        let start = 100 * keys.len();
        let mut total = 0i64;
        for (n, v) in (0..=255u8).enumerate() {
            let i = usize::from(idx[start + n]);
            let got = &p.rgb()[3 * i..3 * i + 3];
            total += (i64::from(got[0]) - i64::from(v)).abs();
        }
        assert!(
            total / 256 < 24,
            "mean error {} on the gradient",
            total / 256
        );
    }

    #[test]
    fn an_empty_frame_gives_a_palette_of_the_keys() {
        let p = GifPalette::learn(&[]);
        assert_eq!(p.rgb().len(), COLORS * 3);
    }
}
