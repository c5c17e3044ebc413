//! The one font of the figures and the animation captions: egui's bundled Ubuntu Light,
//! registered with plotters' ab_glyph backend (no system fonts are needed or read). In the
//! library so that the workbench's animation export reaches it as well as the binary.

use std::sync::Once;

/// The family name to use in plotters' text styles (`("sans-serif", size)`).
pub const FAMILY: &str = "sans-serif";

/// Register the bundled font with plotters under [`FAMILY`] (normal, bold and italic styles all
/// map to it). Idempotent; call before drawing any text.
pub fn register() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        use plotters::style::FontStyle;
        for style in [
            FontStyle::Normal,
            FontStyle::Bold,
            FontStyle::Italic,
            FontStyle::Oblique,
        ] {
            // The bytes are a valid TrueType font shipped inside egui; failure is impossible
            // short of a corrupt crate, and then text is simply not drawn.
            let _ =
                plotters::style::register_font(FAMILY, style, epaint_default_fonts::UBUNTU_LIGHT);
        }
    });
}

#[cfg(test)]
mod tests {
    use plotters::prelude::*;

    /// The registered font draws glyphs: text on a white bitmap leaves dark pixels.
    #[test]
    fn text_draws_with_the_bundled_font() {
        super::register();
        let (w, h) = (200u32, 40u32);
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            root.draw(&Text::new(
                "ZMP x (mm)",
                (5, 5),
                (super::FAMILY, 20).into_font(),
            ))
            .expect("draw text");
            root.present().expect("present");
        }
        let dark = buf.chunks(3).filter(|p| p[0] < 128).count();
        assert!(dark > 50, "only {dark} dark pixels: the font did not draw");
    }
}
