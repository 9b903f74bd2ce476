//! Figures of the study, drawn with `plotters`: one drawing routine per figure, run on
//! the SVG backend (for files and the HTML report) or on the bitmap backend (PNG).
//!
//! - [`curves`]: gait-cycle curves per variable, each group's mean ± SEM, mean toe-off,
//!   the stretches where the groups differ and the normal band (the paper's Fig. 3);
//! - [`scatter`]: each correlation of the study with ρ, p and n in its panel;
//! - [`flow`]: the cohort flow as a diagram (boxes and counts per criterion);
//! - [`sticks`]: stick figures of the model before and after contraction, lateral,
//!   frontal and top views (the paper's Figs. 1 and 2).
//!
//! Text is set in DejaVu Sans, embedded in the binary (`assets/DejaVuSans.ttf`,
//! licence beside it) and registered with plotters' `ab_glyph` font backend, so a
//! PNG has its labels on a machine without system fonts, and text widths in the SVG
//! are measured with the same font. The SVG names the family `sans-serif`.

pub mod curves;
pub mod flow;
pub mod indices;
pub mod patient;
pub mod png;
pub mod scatter;
pub mod sticks;

use std::path::Path;
use std::sync::Once;

use anyhow::{anyhow, Context};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

/// The family every text of every figure is set in (registered to DejaVu Sans).
pub const FONT: &str = "sans-serif";

static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Registers the embedded font once per process (plotters' `ab_glyph` backend draws
/// and measures text only with registered fonts).
pub fn register_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is compiled in; it parses or the build is broken.
        if plotters::style::register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_err() {
            unreachable!("the embedded DejaVu Sans does not parse");
        }
    });
}

/// The result of drawing on a backend.
pub type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A figure that can be drawn on any plotters backend.
pub trait Figure {
    /// File stem (`curves`, `scatter`, ...).
    fn name(&self) -> &str;
    /// Width and height, px.
    fn size(&self) -> (u32, u32);
    /// Draws the whole figure on `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB>;
}

/// An image format for figure files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageFormat {
    Svg,
    Png,
}

impl ImageFormat {
    pub fn extension(self) -> &'static str {
        match self {
            ImageFormat::Svg => "svg",
            ImageFormat::Png => "png",
        }
    }
}

/// The figure as an SVG document.
pub fn to_svg<F: Figure>(figure: &F) -> anyhow::Result<String> {
    register_fonts();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, figure.size()).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| anyhow!("drawing {}: {e}", figure.name()))?;
        figure
            .draw(&root)
            .map_err(|e| anyhow!("drawing {}: {e}", figure.name()))?;
        root.present()
            .map_err(|e| anyhow!("drawing {}: {e}", figure.name()))?;
    }
    Ok(out)
}

/// The figure as a PNG file (8-bit RGB).
pub fn to_png<F: Figure>(figure: &F) -> anyhow::Result<Vec<u8>> {
    register_fonts();
    let (w, h) = figure.size();
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let font = ab_glyph::FontRef::try_from_slice(DEJAVU_SANS)
            .context("parsing the embedded DejaVu Sans")?;
        let root = png::PngBackend::new(&mut rgb, (w, h), font).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| anyhow!("drawing {}: {e}", figure.name()))?;
        figure
            .draw(&root)
            .map_err(|e| anyhow!("drawing {}: {e}", figure.name()))?;
        root.present()
            .map_err(|e| anyhow!("drawing {}: {e}", figure.name()))?;
    }
    let mut out = Vec::new();
    {
        let mut enc = ::png::Encoder::new(&mut out, w, h);
        enc.set_color(::png::ColorType::Rgb);
        enc.set_depth(::png::BitDepth::Eight);
        let mut writer = enc.write_header().context("encoding PNG")?;
        writer.write_image_data(&rgb).context("encoding PNG")?;
    }
    Ok(out)
}

/// Writes the figure to `dir/<name>.<ext>`; returns the path.
pub fn write<F: Figure>(
    figure: &F,
    dir: &Path,
    format: ImageFormat,
) -> anyhow::Result<std::path::PathBuf> {
    let path = dir.join(format!("{}.{}", figure.name(), format.extension()));
    let bytes = match format {
        ImageFormat::Svg => to_svg(figure)?.into_bytes(),
        ImageFormat::Png => to_png(figure)?,
    };
    std::fs::write(&path, bytes).with_context(|| format!("writing {}", path.display()))?;
    Ok(path)
}

/// Colours of the groups, in order (Okabe–Ito palette: distinguishable with colour
/// vision deficiency): hemiplegia blue, diplegia vermilion, then others.
pub const GROUP_COLOURS: [RGBColor; 4] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
];

/// The colour of group `i`.
pub fn group_colour(i: usize) -> RGBColor {
    GROUP_COLOURS[i % GROUP_COLOURS.len()]
}

/// The bar that marks significant stretches (only used there, so tests find it).
pub const SIGNIFICANCE_COLOUR: RGBColor = RGBColor(40, 40, 40);

/// The normal band behind the curves.
pub const NORMAL_COLOUR: RGBColor = RGBColor(200, 200, 200);

/// A p-value as printed in every panel and table: 3 decimals, or 3 significant
/// digits in scientific notation below 0.001.
pub fn format_p(p: f64) -> String {
    if p >= 0.001 {
        format!("{p:.3}")
    } else {
        format!("{p:.2e}")
    }
}

/// A text style of the figure font.
pub fn font(size: f64) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p_values_print_as_reported() {
        assert_eq!(format_p(0.04567), "0.046");
        assert_eq!(format_p(0.00012345), "1.23e-4");
    }
}
