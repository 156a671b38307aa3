//! The SVG every chart is drawn on: plotters' SVG backend with one change, how big a
//! text is estimated to be. plotters estimates it from the font size natively but
//! lays a DOM element out for each label on wasm32, which ties a chart's bytes to the
//! browser's fonts, forces a layout of the whole page per label and cannot run
//! where there is no document (a worker, node). Here every target uses the native
//! estimate, so the page's charts are the CLI's bytes and can be drawn anywhere.

use plotters::prelude::SVGBackend;
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

/// plotters' SVG backend writing into a `String`, text measured by [`text_size`].
pub struct Svg<'a>(SVGBackend<'a>);

impl<'a> Svg<'a> {
    /// An SVG document of `size` pixels, written into `buf`.
    pub fn new(buf: &'a mut String, size: (u32, u32)) -> Self {
        Svg(SVGBackend::with_string(buf, size))
    }
}

/// The box a text of `size` pixels takes: plotters' own estimate for targets with no
/// font library (an em of size/1.24², 0.7 em per UTF-8 byte, 1.24 em high), which an
/// SVG viewer's fonts only approximate anyway.
pub fn text_size(text: &str, size: f64) -> (u32, u32) {
    let em = size / 1.24 / 1.24;
    let width = (em * 0.7 * text.len() as f64).round() as i32;
    let (top, bottom) = (-em.round() as i32, (em * 0.24).round() as i32);
    (width as u32, (bottom - top) as u32)
}

type Drawn = Result<(), DrawingErrorKind<std::io::Error>>;

impl DrawingBackend for Svg<'_> {
    type ErrorType = std::io::Error;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }

    fn ensure_prepared(&mut self) -> Drawn {
        self.0.ensure_prepared()
    }

    fn present(&mut self) -> Drawn {
        self.0.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Drawn {
        self.0.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(&mut self, from: BackendCoord, to: BackendCoord, style: &S) -> Drawn {
        self.0.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Drawn {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Drawn {
        self.0.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Drawn {
        self.0.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Drawn {
        self.0.fill_polygon(vert, style)
    }

    fn draw_text<S: BackendTextStyle>(&mut self, text: &str, style: &S, pos: BackendCoord) -> Drawn {
        self.0.draw_text(text, style, pos)
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        Ok(text_size(text, style.size()))
    }

    fn blit_bitmap(&mut self, pos: BackendCoord, (w, h): (u32, u32), src: &[u8]) -> Drawn {
        self.0.blit_bitmap(pos, (w, h), src)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_text_is_measured_from_its_font_size_and_bytes() {
        // 15 px: an em of 9.755 px; "0.5" is 3 bytes of 0.7 em, "κ" 2 bytes.
        assert_eq!(text_size("0.5", 15.0), (20, 12));
        assert_eq!(text_size("κ", 15.0), (14, 12));
        assert_eq!(text_size("", 20.0), (0, 16));
    }
}
