//! The colour scale of a map's numbers: viridis over the range of the values,
//! the bar beside the map that labels it, and the short numbers of its ticks.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::plot::theme::{text_style, TEXT_SIZE};
use crate::plot::{DrawResult, Theme};

/// Viridis at nine even steps, low to high.
const SCALE: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// The colour of `u` in [0, 1] on the scale.
pub(super) fn scale_color(u: f64) -> RGBColor {
    let x = u.clamp(0.0, 1.0) * (SCALE.len() - 1) as f64;
    let i = (x.floor() as usize).min(SCALE.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (SCALE[i], SCALE[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A number for a tick: three significant digits, no trailing zeros.
pub(super) fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    if v.abs() >= 1e5 || v.abs() < 1e-3 {
        return format!("{v:.2e}");
    }
    let decimals = (2.0 - v.abs().log10().floor()).max(0.0) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').into()
    } else {
        text
    }
}

/// The range of the finite values, widened when they are all equal.
pub(super) fn value_range(values: &[f64]) -> (f64, f64) {
    let (lo, hi) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        (0.0, 1.0)
    } else if lo == hi {
        let pad = (0.05 * lo.abs()).max(0.5);
        (lo - pad, hi + pad)
    } else {
        (lo, hi)
    }
}

/// The colour bar in `bar`: the scale from `lo` to `hi` in 128 steps, its axis
/// titled `title`.
pub(super) fn draw_colour_bar<DB: DrawingBackend>(
    bar: &DrawingArea<DB, Shift>,
    title: String,
    (lo, hi): (f64, f64),
    theme: &Theme,
) -> DrawResult<DB> {
    let steps = 128;
    let mut scale = ChartBuilder::on(bar)
        .margin(8)
        .margin_top(0)
        .margin_right(16)
        .x_label_area_size(38)
        .y_label_area_size(96)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    scale
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(title)
        .label_style(text_style(TEXT_SIZE, theme.text))
        .axis_desc_style(text_style(TEXT_SIZE, theme.text))
        .y_label_formatter(&|v| short(*v))
        .draw()?;
    scale.draw_series((0..steps).map(|k| {
        let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
        Rectangle::new(
            [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
            scale_color(0.5 * (a + b)).filled(),
        )
    }))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_runs_from_its_first_to_its_last_colour_and_ticks_are_short() {
        assert_eq!(scale_color(0.0), RGBColor(68, 1, 84));
        assert_eq!(scale_color(1.0), RGBColor(253, 231, 37));
        assert_eq!(scale_color(2.0), scale_color(1.0));
        assert_eq!(scale_color(0.0625), RGBColor(70, 23, 103));
        assert_eq!(short(0.25), "0.25");
        assert_eq!(short(1234.6), "1235");
        assert_eq!(short(0.123456), "0.123");
        assert_eq!(short(2e-5), "2.00e-5");
        assert_eq!(value_range(&[2.0, f64::NAN, 2.0]), (1.5, 2.5));
    }
}
