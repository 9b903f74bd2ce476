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

pub mod ci_band;
pub mod curves;
pub mod field;
pub mod flow;
pub mod indices;
pub mod patient;
pub mod png;
pub mod scatter;
pub mod spm_strip;
pub mod sticks;

use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::error::PagesError;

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
    /// Scalable vector graphics (text as text, in the [`FONT`] family).
    Svg,
    /// 8-bit RGB bitmap, text rasterised with the embedded DejaVu Sans.
    Png,
}

impl ImageFormat {
    /// The file extension: `svg` or `png`.
    pub fn extension(self) -> &'static str {
        match self {
            ImageFormat::Svg => "svg",
            ImageFormat::Png => "png",
        }
    }

    /// The file name of `figure` in this format: `<name>.<extension>`.
    pub fn file_name<F: Figure>(self, figure: &F) -> String {
        format!("{}.{}", figure.name(), self.extension())
    }
}

/// A drawing error as [`PagesError::Draw`], naming the figure.
fn draw_error<F: Figure, E: std::fmt::Display>(figure: &F) -> impl Fn(E) -> PagesError + '_ {
    move |e| PagesError::Draw {
        figure: figure.name().to_owned(),
        message: e.to_string(),
    }
}

/// Fills `root` white, draws `figure` on it and presents it.
fn draw_on<F: Figure, DB: DrawingBackend>(
    figure: &F,
    root: &DrawingArea<DB, Shift>,
) -> Result<(), PagesError> {
    root.fill(&WHITE).map_err(draw_error(figure))?;
    figure.draw(root).map_err(draw_error(figure))?;
    root.present().map_err(draw_error(figure))
}

/// The figure as an SVG document.
pub fn to_svg<F: Figure>(figure: &F) -> Result<String, PagesError> {
    register_fonts();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, figure.size()).into_drawing_area();
        draw_on(figure, &root)?;
    }
    Ok(out)
}

/// The figure as a PNG file (8-bit RGB).
pub fn to_png<F: Figure>(figure: &F) -> Result<Vec<u8>, PagesError> {
    register_fonts();
    let (w, h) = figure.size();
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let font = ab_glyph::FontRef::try_from_slice(DEJAVU_SANS).map_err(PagesError::Font)?;
        let root = png::PngBackend::new(&mut rgb, (w, h), font).into_drawing_area();
        draw_on(figure, &root)?;
    }
    let encoding = |source| PagesError::PngEncoding {
        figure: figure.name().to_owned(),
        source,
    };
    let mut out = Vec::new();
    {
        let mut enc = ::png::Encoder::new(&mut out, w, h);
        enc.set_color(::png::ColorType::Rgb);
        enc.set_depth(::png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(encoding)?;
        writer.write_image_data(&rgb).map_err(encoding)?;
    }
    Ok(out)
}

/// The figure's file in `format`: the SVG document's bytes or the PNG file.
pub fn render<F: Figure>(figure: &F, format: ImageFormat) -> Result<Vec<u8>, PagesError> {
    match format {
        ImageFormat::Svg => to_svg(figure).map(String::into_bytes),
        ImageFormat::Png => to_png(figure),
    }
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

/// A text style of the figure font.
pub fn font(size: f64) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}
