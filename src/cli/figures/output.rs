//! Writing a figure as PNG and/or SVG: the formats, the one drawing entry point that both
//! plotters backends go through, and the atomic writes.

use super::super::CliResult;
use anyhow::Context;
use halfstep::render::font;
use image::RgbaImage;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Which files a figure is written as (`--format`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Format {
    /// PNG only.
    Png,
    /// SVG only.
    Svg,
    /// Both (the default).
    #[default]
    Both,
}

impl Format {
    /// Whether a PNG is written.
    pub fn png(self) -> bool {
        matches!(self, Format::Png | Format::Both)
    }
    /// Whether an SVG is written.
    pub fn svg(self) -> bool {
        matches!(self, Format::Svg | Format::Both)
    }
}

/// A figure drawn by plotters on any backend; an optional bitmap underneath (a render).
pub(super) trait Plot {
    /// Size in pixels (the SVG's user units).
    fn size(&self) -> (u32, u32);
    /// Draws everything but the underlay.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> CliResult
    where
        DB::ErrorType: 'static;
    /// A bitmap placed at `(x, y)` before drawing (PNG: its pixels; SVG: an embedded PNG).
    fn underlay(&self) -> Option<(u32, u32, &RgbaImage)> {
        None
    }
}

/// The plot as an RGBA image.
pub(super) fn plot_rgba(p: &impl Plot) -> CliResult<RgbaImage> {
    font::register();
    let (w, h) = p.size();
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    if let Some((x0, y0, img)) = p.underlay() {
        for (x, y, px) in img.enumerate_pixels() {
            let (x, y) = (x + x0, y + y0);
            if x < w && y < h {
                let a = f32::from(px.0[3]) / 255.0;
                let k = (y as usize * w as usize + x as usize) * 3;
                for c in 0..3 {
                    let v = f32::from(px.0[c]) * a + 255.0 * (1.0 - a);
                    buf[k + c] = v.round() as u8;
                }
            }
        }
    }
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        p.draw(&root)?;
        root.present().context("drawing the PNG")?;
    }
    let rgba: Vec<u8> = buf
        .chunks_exact(3)
        .flat_map(|c| [c[0], c[1], c[2], 255])
        .collect();
    RgbaImage::from_raw(w, h, rgba).context("figure buffer size")
}

/// The plot as an SVG document.
pub(super) fn plot_svg(p: &impl Plot) -> CliResult<String> {
    font::register();
    let (w, h) = p.size();
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, (w, h)).into_drawing_area();
        p.draw(&root)?;
        root.present().context("drawing the SVG")?;
    }
    if let Some((x, y, img)) = p.underlay() {
        let png = halfstep::render::offscreen::encode_png(img.width(), img.height(), img.as_raw())?;
        let tag = format!(
            "<image x=\"{x}\" y=\"{y}\" width=\"{}\" height=\"{}\" href=\"data:image/png;base64,{}\"/>\n",
            img.width(),
            img.height(),
            base64(&png)
        );
        // Right after the opening <svg …> tag: the render lies under everything drawn.
        let at = s
            .find("<svg")
            .and_then(|i| s[i..].find('>').map(|j| i + j + 1))
            .context("plotters wrote no <svg> tag")?;
        s.insert_str(at, &format!("\n{tag}"));
    }
    Ok(s)
}

/// Writes `stem.png` and/or `stem.svg` in `dir` (atomically); returns the files written.
pub(super) fn write_plot(
    p: &impl Plot,
    dir: &Path,
    stem: &str,
    format: Format,
) -> CliResult<Vec<PathBuf>> {
    let mut out = Vec::new();
    if format.png() {
        let img = plot_rgba(p)?;
        let file = dir.join(format!("{stem}.png"));
        write_png(&file, &img)?;
        out.push(file);
    }
    if format.svg() {
        let file = dir.join(format!("{stem}.svg"));
        write_file(&file, plot_svg(p)?.as_bytes())?;
        out.push(file);
    }
    Ok(out)
}

/// Writes an RGBA image as a PNG file, atomically.
pub(super) fn write_png(path: &Path, img: &RgbaImage) -> CliResult {
    let png = halfstep::render::offscreen::encode_png(img.width(), img.height(), img.as_raw())?;
    write_file(path, &png)
}

/// Writes bytes atomically, with the path in the error.
pub(super) fn write_file(path: &Path, bytes: &[u8]) -> CliResult {
    halfstep::io::write_atomic(path, bytes)
        .with_context(|| format!("{}: cannot write", path.display()))
}

/// Standard base64 (RFC 4648, with padding).
pub(super) fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc4648_vectors() {
        for (i, o) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(i.as_bytes()), o, "{i}");
        }
    }

    #[test]
    fn formats_select_files() {
        assert!(Format::Png.png() && !Format::Png.svg());
        assert!(!Format::Svg.png() && Format::Svg.svg());
        assert!(Format::Both.png() && Format::Both.svg());
    }
}
