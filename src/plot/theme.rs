//! The look every chart shares: the schemes' colours, the colours of a light or
//! dark theme besides the curves, and the text sizes and font plotters draws
//! titles and labels in.

use plotters::prelude::*;

use crate::scheme::Scheme;

/// The colour of a scheme in every chart and legend (the page reads the same from
/// the module). The Okabe-Ito palette, whose five colours stay apart under
/// protanopia, deuteranopia and tritanopia, each darkened or lightened into the
/// band of luminance that gives at least 3.25:1 against both themes' chart
/// backgrounds (WCAG 1.4.11), without bringing any two closer under those
/// deficiencies than Okabe-Ito's own: `scripts/colour-check.py` (run by `npm test`)
/// reads them here and checks both.
pub fn color(scheme: Scheme) -> RGBColor {
    match scheme {
        Scheme::Direct => RGBColor(11, 117, 188),
        Scheme::Indirect => RGBColor(187, 82, 39),
        Scheme::Smc => RGBColor(23, 162, 113),
        Scheme::Damwooc => RGBColor(208, 106, 159),
        Scheme::Iamwooc => RGBColor(184, 134, 0),
    }
}

/// Text sizes as plotters takes them; its SVG backend writes size / 1.24, so these
/// are 15.3 px for the title and 12.9 px for every other text.
pub(super) const TITLE_SIZE: f64 = 19.0;
pub(super) const TEXT_SIZE: f64 = 16.0;

/// The opacity of a map's cell not run yet (and of its legend swatch): the colour
/// of the cell that stands in for it, faded towards the background.
pub(super) const NOT_RUN_OPACITY: f64 = 0.3;

/// The colour a line is given to be drawn in the theme's text colour (the reference
/// q_d, black on light charts and light on dark ones).
pub const REFERENCE: RGBColor = RGBColor(0, 0, 0);

/// The colours of a chart besides its curves: light (the CLI's figures, the page's
/// default) or dark (the page under a dark colour scheme).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Theme {
    pub background: RGBColor,
    pub text: RGBColor,
    /// The mesh's bold and light lines.
    pub grid: RGBColor,
    pub fine_grid: RGBColor,
}

impl Theme {
    pub const LIGHT: Theme = Theme {
        background: RGBColor(255, 255, 255),
        text: RGBColor(0, 0, 0),
        grid: RGBColor(205, 205, 205),
        fine_grid: RGBColor(238, 238, 238),
    };
    pub const DARK: Theme = Theme {
        background: RGBColor(32, 34, 38),
        text: RGBColor(232, 232, 234),
        grid: RGBColor(80, 82, 88),
        fine_grid: RGBColor(48, 50, 55),
    };

    /// "light" or "dark".
    pub fn from_name(name: &str) -> Option<Theme> {
        match name {
            "light" => Some(Theme::LIGHT),
            "dark" => Some(Theme::DARK),
            _ => None,
        }
    }

    /// A line's colour as drawn: the reference takes the text colour.
    pub(super) fn ink(&self, color: RGBColor) -> RGBColor {
        if color == REFERENCE {
            self.text
        } else {
            color
        }
    }
}

/// Sans-serif text of plotters size `size` in `color`.
pub(super) fn text_style(size: f64, color: RGBColor) -> TextStyle<'static> {
    ("sans-serif", size).into_font().color(&color)
}
