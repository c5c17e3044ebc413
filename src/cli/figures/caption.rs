//! Captions, legends and scale bars around a rendered image: the 3D posture figures, the top
//! views and any other render (animation frames). A strip above the image holds the title, a
//! caption line (scenario, controller, time, grid spacing) and one label per panel; a strip
//! below holds each panel's scale bar and the legend. The render itself is not drawn over, so
//! nothing hides it. [`annotate_rgba`] gives the annotated bitmap, [`annotate_svg`] the same as
//! SVG (the render embedded as a PNG, every word a real `<text>` element).

use super::super::CliResult;
use super::output::{Plot, plot_rgba, plot_svg};
use halfstep::render::font::FAMILY;
use image::RgbaImage;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// How a legend entry's swatch is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A thick line (a trace or a curve).
    Line,
    /// A thin dashed line.
    Dashed,
    /// A rectangle's outline (a polygon drawn as its edge).
    Outline,
    /// A filled disc (a point).
    Dot,
    /// A ring (an unfilled point).
    Ring,
    /// A cross.
    Cross,
    /// A filled square (an area or a band).
    Area,
}

/// One legend entry: a swatch in a colour and its label.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendItem {
    /// What it is ("actual ZMP").
    pub label: String,
    /// sRGB colour.
    pub rgb: [u8; 3],
    /// The swatch.
    pub mark: Mark,
}

impl LegendItem {
    /// An entry from its parts.
    pub fn new(label: impl Into<String>, rgb: [u8; 3], mark: Mark) -> Self {
        Self {
            label: label.into(),
            rgb,
            mark,
        }
    }
}

/// One panel of a rendered image (a horizontal slice of it): a label above it and, for an
/// orthographic view, a scale bar below it.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Left edge in the image, px.
    pub x_px: u32,
    /// Width, px.
    pub width_px: u32,
    /// The label above the panel ("start, t = 0 ms"); empty for none.
    pub label: String,
    /// Image pixels per metre on the ground, for a scale bar in mm; `None` for no bar.
    pub px_per_m: Option<f64>,
}

/// What goes around a rendered image.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Annotation {
    /// The first line of the strip above (larger).
    pub title: String,
    /// The second line (scenario, controller, time, grid spacing); empty for none.
    pub caption: String,
    /// The image's panels (labels and scale bars); empty for none.
    pub panels: Vec<Panel>,
    /// The legend below the image; empty for none.
    pub legend: Vec<LegendItem>,
}

const TITLE_PX: u32 = 22;
const TEXT_PX: u32 = 16;
const ROW_PX: u32 = 24;
const SCALE_ROW_PX: u32 = 40;
/// Legend rows, px.
pub const LEGEND_ROW_PX: u32 = ROW_PX;

impl Annotation {
    /// Heights of the strips above and below an image `width` px wide.
    pub fn strips(&self, width: u32) -> (u32, u32) {
        let mut top = 10 + TITLE_PX + 8;
        if !self.caption.is_empty() {
            top += ROW_PX;
        }
        if self.panels.iter().any(|p| !p.label.is_empty()) {
            top += ROW_PX;
        }
        let mut bottom = 0;
        if self.panels.iter().any(|p| p.px_per_m.is_some()) {
            bottom += SCALE_ROW_PX;
        }
        let rows = legend_layout(&self.legend, width).0;
        if rows > 0 {
            bottom += rows * ROW_PX + 12;
        }
        (top, bottom)
    }
}

/// A legend's layout over `width` px: (rows, columns, column width px). Columns are as wide as
/// the longest label needs (estimated at 8 px a character of the 16 px font).
pub fn legend_layout(items: &[LegendItem], width: u32) -> (u32, u32, u32) {
    if items.is_empty() {
        return (0, 0, 0);
    }
    let longest = items
        .iter()
        .map(|i| i.label.chars().count())
        .max()
        .unwrap_or(0) as u32;
    let col_w = 48 + 8 * longest + 28;
    let cols = ((width.saturating_sub(14)) / col_w).clamp(1, items.len() as u32);
    (items.len().div_ceil(cols as usize) as u32, cols, col_w)
}

/// `image` with the annotation's strips above and below it (the same width; the height grows by
/// [`Annotation::strips`]).
pub fn annotate_rgba(image: &RgbaImage, a: &Annotation) -> CliResult<RgbaImage> {
    plot_rgba(&Annotated { image, a })
}

/// The same as [`annotate_rgba`] as an SVG document: the render embedded as a base64 PNG
/// `<image>`, the strips' words as `<text>`.
pub fn annotate_svg(image: &RgbaImage, a: &Annotation) -> CliResult<String> {
    plot_svg(&Annotated { image, a })
}

/// An image and its annotation, as a [`Plot`] with the image as underlay.
pub(super) struct Annotated<'a> {
    /// The render.
    pub image: &'a RgbaImage,
    /// What goes around it.
    pub a: &'a Annotation,
}

impl Plot for Annotated<'_> {
    fn size(&self) -> (u32, u32) {
        let (t, b) = self.a.strips(self.image.width());
        (self.image.width(), t + self.image.height() + b)
    }
    fn underlay(&self) -> Option<(u32, u32, &RgbaImage)> {
        Some((0, self.a.strips(self.image.width()).0, self.image))
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> CliResult
    where
        DB::ErrorType: 'static,
    {
        let (w, h) = (self.image.width() as i32, self.image.height() as i32);
        let (top, _) = self.a.strips(self.image.width());
        let top = top as i32;
        let text = |s: &str, x: i32, y: i32, size: u32, anchor: HPos| {
            root.draw(&Text::new(
                s.to_string(),
                (x, y),
                (FAMILY, size)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(anchor, VPos::Center)),
            ))
        };
        let mut y = 10 + TITLE_PX as i32 / 2;
        text(&self.a.title, 12, y, TITLE_PX, HPos::Left)?;
        y += TITLE_PX as i32 / 2 + 8;
        if !self.a.caption.is_empty() {
            text(
                &self.a.caption,
                12,
                y + ROW_PX as i32 / 2,
                TEXT_PX,
                HPos::Left,
            )?;
            y += ROW_PX as i32;
        }
        if self.a.panels.iter().any(|p| !p.label.is_empty()) {
            for p in &self.a.panels {
                let cx = (p.x_px + p.width_px / 2) as i32;
                text(&p.label, cx, y + ROW_PX as i32 / 2, TEXT_PX, HPos::Center)?;
            }
        }
        let mut y = top + h;
        if self.a.panels.iter().any(|p| p.px_per_m.is_some()) {
            for p in &self.a.panels {
                if let Some(ppm) = p.px_per_m {
                    scale_bar(
                        root,
                        p.x_px as i32 + 14,
                        y + SCALE_ROW_PX as i32 / 2,
                        ppm,
                        p.width_px,
                    )?;
                }
            }
            y += SCALE_ROW_PX as i32;
        }
        if !self.a.legend.is_empty() {
            let rows = legend_layout(&self.a.legend, w as u32).0;
            let area = root
                .clone()
                .shrink((0, y + 6), (w as u32, rows * ROW_PX + 6));
            draw_legend(&area, &self.a.legend, w as u32)?;
        }
        Ok(())
    }
}

/// A scale bar at `(x, y)` (its left end, vertical centre): a nice length in mm near a fifth of
/// `panel_w` px, with its length written after it.
fn scale_bar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    x: i32,
    y: i32,
    px_per_m: f64,
    panel_w: u32,
) -> CliResult
where
    DB::ErrorType: 'static,
{
    let mm = nice_length_mm(f64::from(panel_w) / 5.0 / px_per_m * 1e3);
    let len = (mm * 1e-3 * px_per_m).round() as i32;
    let style = ShapeStyle::from(&BLACK).stroke_width(3);
    root.draw(&PathElement::new(vec![(x, y), (x + len, y)], style))?;
    for xe in [x, x + len] {
        root.draw(&PathElement::new(vec![(xe, y - 7), (xe, y + 7)], style))?;
    }
    root.draw(&Text::new(
        format!("{} mm", trim_number(mm)),
        (x + len + 10, y),
        (FAMILY, TEXT_PX)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Center)),
    ))?;
    Ok(())
}

/// The largest of 1, 2, 5 × 10^k mm at or below `mm` (1 mm at least).
pub fn nice_length_mm(mm: f64) -> f64 {
    if !(mm.is_finite() && mm >= 1.0) {
        return 1.0;
    }
    let e = 10f64.powf(mm.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * e)
        .find(|&c| c <= mm * (1.0 + 1e-12))
        .unwrap_or(e)
}

/// A number without trailing zeros ("100", "2.5").
fn trim_number(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// A legend on `area` (from its top left): entries row by row in the columns of
/// [`legend_layout`] over `width` px.
pub fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    items: &[LegendItem],
    width: u32,
) -> CliResult
where
    DB::ErrorType: 'static,
{
    let (_, cols, col_w) = legend_layout(items, width);
    let cols = cols.max(1) as usize;
    for (k, it) in items.iter().enumerate() {
        let x = 14 + (k % cols) as i32 * col_w as i32;
        let y = (k / cols) as i32 * ROW_PX as i32 + ROW_PX as i32 / 2;
        swatch(area, x, y, it.rgb, it.mark)?;
        area.draw(&Text::new(
            it.label.clone(),
            (x + 48, y),
            (FAMILY, TEXT_PX)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
    }
    Ok(())
}

/// A 36 px wide swatch with its left end at `(x, y)`.
fn swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    x: i32,
    y: i32,
    rgb: [u8; 3],
    mark: Mark,
) -> CliResult
where
    DB::ErrorType: 'static,
{
    let c = RGBColor(rgb[0], rgb[1], rgb[2]);
    let (xm, xe) = (x + 18, x + 36);
    match mark {
        Mark::Line => {
            area.draw(&PathElement::new(vec![(x, y), (xe, y)], c.stroke_width(4)))?;
        }
        Mark::Dashed => {
            for k in 0..3 {
                let x0 = x + k * 14;
                area.draw(&PathElement::new(
                    vec![(x0, y), (x0 + 8, y)],
                    c.stroke_width(2),
                ))?;
            }
        }
        Mark::Outline => {
            area.draw(&Rectangle::new(
                [(x + 2, y - 7), (xe - 2, y + 7)],
                c.stroke_width(2),
            ))?;
        }
        Mark::Dot => {
            area.draw(&Circle::new((xm, y), 6, c.filled()))?;
        }
        Mark::Ring => {
            area.draw(&Circle::new((xm, y), 6, c.stroke_width(2)))?;
        }
        Mark::Cross => {
            area.draw(&Cross::new((xm, y), 6, c.stroke_width(2)))?;
        }
        Mark::Area => {
            area.draw(&Rectangle::new(
                [(x + 2, y - 7), (xe - 2, y + 7)],
                c.mix(0.35).filled(),
            ))?;
        }
    }
    Ok(())
}

/// sRGB float colour of the scene palette → 8-bit.
pub fn rgb8(c: halfstep::scene::Rgba) -> [u8; 3] {
    [0, 1, 2].map(|k| (c[k].clamp(0.0, 1.0) * 255.0).round() as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_lengths() {
        assert_eq!(nice_length_mm(37.0), 20.0);
        assert_eq!(nice_length_mm(100.0), 100.0);
        assert_eq!(nice_length_mm(99.0), 50.0);
        assert_eq!(nice_length_mm(0.2), 1.0);
        assert_eq!(nice_length_mm(f64::NAN), 1.0);
        assert_eq!(trim_number(100.0), "100");
        assert_eq!(trim_number(2.5), "2.5");
    }

    fn sample() -> Annotation {
        Annotation {
            title: "Fig. X".into(),
            caption: "scenario s, controller PID, t = 12 ms".into(),
            panels: vec![Panel {
                x_px: 0,
                width_px: 400,
                label: "start".into(),
                px_per_m: Some(2000.0),
            }],
            legend: vec![
                LegendItem::new("actual ZMP", [255, 0, 0], Mark::Line),
                LegendItem::new("CoM", [0, 0, 255], Mark::Dot),
            ],
        }
    }

    /// The image is copied unchanged between the strips; the strips carry dark text pixels
    /// and the legend's colours.
    #[test]
    fn annotation_keeps_the_image_and_draws_the_strips() {
        let img = RgbaImage::from_pixel(400, 100, image::Rgba([10, 200, 30, 255]));
        let a = sample();
        let (top, bottom) = a.strips(400);
        let out = annotate_rgba(&img, &a).unwrap();
        assert_eq!(out.dimensions(), (400, top + 100 + bottom));
        for y in top..top + 100 {
            assert_eq!(out.get_pixel(200, y).0, [10, 200, 30, 255], "row {y}");
        }
        let dark = (0..top)
            .flat_map(|y| (0..400).map(move |x| (x, y)))
            .filter(|&(x, y)| out.get_pixel(x, y).0[0] < 100)
            .count();
        assert!(dark > 100, "title text: {dark} dark pixels");
        let red = out.pixels().filter(|p| p.0[..3] == [255, 0, 0]).count();
        assert!(red > 20, "legend swatch: {red} red pixels");
    }

    #[test]
    fn annotation_svg_has_the_image_and_the_words() {
        let img = RgbaImage::from_pixel(400, 100, image::Rgba([10, 200, 30, 255]));
        let svg = annotate_svg(&img, &sample()).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let texts: Vec<String> = doc
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .map(|n| n.text().unwrap_or("").trim().to_string())
            .collect();
        for want in ["Fig. X", "start", "actual ZMP", "CoM", "20 mm"] {
            assert!(texts.iter().any(|t| t == want), "{want} in {texts:?}");
        }
        let image = doc.descendants().find(|n| n.has_tag_name("image")).unwrap();
        assert!(
            image
                .attribute("href")
                .unwrap()
                .starts_with("data:image/png;base64,")
        );
    }
}
