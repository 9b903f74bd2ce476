//! The PNG backend: plotters' bitmap backend with text drawn here, glyph by glyph,
//! from the embedded DejaVu Sans with `ab_glyph`.
//!
//! Why not plotters' own text path: with its `ab_glyph` font backend (plotters 0.3.7)
//! every glyph is placed without its left side bearing and scaled by 1.24 relative to
//! the SVG's `font-size`, so PNG labels ran letters together ("cycle" read "cyde")
//! and were larger than in the SVG. Here a glyph sits at its outline's pixel bounds,
//! the em size equals the SVG's font-size (`size / 1.24`, plotters' convention), and
//! the baseline follows the SVG's `dy` (0.76 em under a top anchor, ±0.5 ex for centre
//! and bottom anchors), so a PNG reads like its SVG.

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use plotters::prelude::*;
use plotters_backend::{
    text_anchor::{HPos, VPos},
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

/// plotters' ratio of a text style's size to the SVG font-size.
const SIZE_PER_EM: f64 = 1.24;
/// Baseline under the anchor for a top anchor, em (the SVG's `dy="0.76em"`).
const TOP_BASELINE_EM: f64 = 0.76;
/// Half an ex of DejaVu Sans (x-height 0.545 em), em (the SVG's `dy="±0.5ex"`).
const HALF_EX_EM: f64 = 0.273;

/// The bitmap backend with correct glyph placement.
pub struct PngBackend<'a> {
    inner: BitMapBackend<'a>,
    font: FontRef<'static>,
}

impl<'a> PngBackend<'a> {
    /// A backend drawing into `buffer` (8-bit RGB, `size.0 × size.1` pixels), its text
    /// set in `font`.
    pub fn new(buffer: &'a mut [u8], size: (u32, u32), font: FontRef<'static>) -> Self {
        PngBackend {
            inner: BitMapBackend::with_buffer(buffer, size),
            font,
        }
    }
}

type Err<'a> = DrawingErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>;

impl<'a> DrawingBackend for PngBackend<'a> {
    type ErrorType = <BitMapBackend<'a> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), Err<'a>> {
        self.inner.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), Err<'a>> {
        self.inner.present()
    }
    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), Err<'a>> {
        self.inner.draw_pixel(point, color)
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), Err<'a>> {
        self.inner.draw_line(from, to, style)
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), Err<'a>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), Err<'a>> {
        self.inner.draw_path(path, style)
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), Err<'a>> {
        self.inner.draw_circle(center, radius, style, fill)
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), Err<'a>> {
        self.inner.fill_polygon(vert, style)
    }
    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        (iw, ih): (u32, u32),
        src: &[u8],
    ) -> Result<(), Err<'a>> {
        self.inner.blit_bitmap(pos, (iw, ih), src)
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), Err<'a>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let em = style.size() / SIZE_PER_EM;
        // PxScale is the font's ascent − descent in px; the em is units_per_em.
        let units = self.font.units_per_em().unwrap_or(2048.0) as f64;
        let px = em * self.font.height_unscaled() as f64 / units;
        let font = self.font.as_scaled(PxScale::from(px as f32));
        // Advance widths with kerning.
        let mut glyphs = Vec::new();
        let mut pen = 0f32;
        let mut prev = None;
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = prev {
                pen += font.kern(p, id);
            }
            glyphs.push((id, pen));
            pen += font.h_advance(id);
            prev = Some(id);
        }
        let width = pen as f64;
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => -width / 2.0,
            HPos::Right => -width,
        };
        let baseline = match style.anchor().v_pos {
            VPos::Top => TOP_BASELINE_EM * em,
            VPos::Center => HALF_EX_EM * em,
            VPos::Bottom => -HALF_EX_EM * em,
        };
        let trans = style.transform();
        let (w, h) = self.get_size();
        let mut pixels = Vec::new();
        for (id, x) in glyphs {
            let glyph = id.with_scale_and_position(
                PxScale::from(px as f32),
                point((dx as f32) + x, baseline as f32),
            );
            if let Some(outline) = self.font.outline_glyph(glyph) {
                let b = outline.px_bounds();
                outline.draw(|gx, gy, cov| {
                    pixels.push((b.min.x as i32 + gx as i32, b.min.y as i32 + gy as i32, cov));
                });
            }
        }
        for (x, y, cov) in pixels {
            let (x, y) = trans.transform(x, y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 && cov > 0.0 {
                let c = BackendColor {
                    alpha: color.alpha * cov.min(1.0) as f64,
                    rgb: color.rgb,
                };
                self.inner.draw_pixel((x, y), c)?;
            }
        }
        Ok(())
    }
}
