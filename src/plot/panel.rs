//! One chart panel over any plotters `DrawingBackend`: its lines, its y axis (fitted
//! to the data or showing the bounds), a legend in a strip above the plotting area
//! (never over the data), and the min/max decimation that keeps a chart's cost
//! independent of the horizon.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Text sizes as plotters takes them; its SVG backend writes size / 1.24, so these
/// are 15.3 px for the title and 12.9 px for every other text.
const TITLE_SIZE: f64 = 19.0;
const TEXT_SIZE: f64 = 16.0;
/// Height of one legend row and the width of a legend swatch, in pixels.
const LEGEND_ROW: i32 = 18;
const SWATCH: i32 = 22;
const MARGIN: i32 = 8;
/// Room for half of the last time label right of the plot.
const RIGHT_MARGIN: i32 = 20;
const Y_LABEL_AREA: i32 = 74;
const X_LABEL_AREA: i32 = 38;

pub const BOUND: RGBColor = RGBColor(120, 120, 120);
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
    fn ink(&self, color: RGBColor) -> RGBColor {
        if color == REFERENCE {
            self.text
        } else {
            color
        }
    }
}
/// The opacities of an ensemble's 5-95 % and 25-75 % bands.
const OUTER_BAND: f64 = 0.16;
const INNER_BAND: f64 = 0.3;
/// The colour of a pinned run's legend entry (its curves keep their scheme's colour).
const PIN_LEGEND: RGBColor = RGBColor(90, 90, 90);

/// Keeps the first and last point and, per pixel column, the points holding the
/// column's minimum and maximum, in time order: what a line chart `width` pixels
/// wide can show.
pub fn decimate(t: &[f64], y: &[f64], t_range: (f64, f64), width: usize) -> Vec<(f64, f64)> {
    // Only the window, and one point either side of it so lines reach its edges.
    let n = t.len().min(y.len());
    let start = t[..n].partition_point(|&tk| tk < t_range.0).saturating_sub(1);
    let end = (t[..n].partition_point(|&tk| tk <= t_range.1) + 1).min(n);
    let (t, y) = (&t[start..end], &y[start..end]);
    let n = t.len();
    if n <= 2 * width.max(1) {
        return (0..n)
            .filter(|&k| y[k].is_finite())
            .map(|k| (t[k], y[k]))
            .collect();
    }
    let span = (t_range.1 - t_range.0).max(f64::MIN_POSITIVE);
    let column = |tk: f64| (((tk - t_range.0) / span) * width as f64).floor() as i64;
    let mut out = Vec::with_capacity(2 * width + 2);
    let mut k = 0;
    while k < n {
        let c = column(t[k]);
        let (mut lo, mut hi) = (k, k);
        let mut j = k;
        while j < n && column(t[j]) == c {
            if y[j] < y[lo] {
                lo = j;
            }
            if y[j] > y[hi] {
                hi = j;
            }
            j += 1;
        }
        let first = if k == 0 { Some(0) } else { None };
        let last = if j == n { Some(n - 1) } else { None };
        let mut picks = [first, Some(lo.min(hi)), Some(lo.max(hi)), last];
        picks.sort();
        let mut prev = None;
        for p in picks.into_iter().flatten() {
            if Some(p) != prev && y[p].is_finite() {
                out.push((t[p], y[p]));
            }
            prev = Some(p);
        }
        k = j;
    }
    out
}

/// One line of a panel: a run's curve (solid) or a pinned run's (dashed).
pub struct Line<'a> {
    /// The legend entry it belongs to: its scheme, or the pin's label.
    pub label: String,
    /// What that legend entry means, for a reader who asks (the scheme's
    /// description, what the reference or a pin is).
    pub about: String,
    /// What a value read off it is called: the label, with the scheme for a pin.
    pub name: String,
    pub color: RGBColor,
    pub dashed: bool,
    /// Drawn as a staircase: a signal held between samples (a digital torque).
    pub steps: bool,
    pub t: &'a [f64],
    pub y: &'a [f64],
}

impl Line<'_> {
    /// The sample nearest to `t`, or None when `t` lies outside the line's time span
    /// by more than half a sample (a run that stopped earlier) or the value is not
    /// finite.
    pub fn value_at(&self, t: f64) -> Option<f64> {
        let n = self.t.len().min(self.y.len());
        if n == 0 {
            return None;
        }
        let k = self.t[..n].partition_point(|&tk| tk < t);
        let nearest = match k {
            0 => 0,
            k if k == n => n - 1,
            k if t - self.t[k - 1] <= self.t[k] - t => k - 1,
            k => k,
        };
        let half = if n > 1 {
            0.5 * (self.t[n - 1] - self.t[0]) / (n - 1) as f64
        } else {
            0.0
        };
        let inside = t >= self.t[0] - half && t <= self.t[n - 1] + half;
        Some(self.y[nearest]).filter(|v| inside && v.is_finite())
    }
}

/// How a panel's y axis is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Fitted to the curves; bounds outside the range are marked by arrows.
    Fit,
    /// Fitted to the curves and the bounds.
    Bounds,
}

impl Scale {
    pub const NAMES: [&'static str; 2] = ["fit", "bounds"];

    pub fn name(self) -> &'static str {
        match self {
            Scale::Fit => "fit",
            Scale::Bounds => "bounds",
        }
    }

    pub fn from_name(name: &str) -> Option<Scale> {
        match name {
            "fit" => Some(Scale::Fit),
            "bounds" => Some(Scale::Bounds),
            _ => None,
        }
    }
}

/// One scheme's spread over an ensemble of runs: the 5-95 % and 25-75 % bands,
/// shaded under the lines, and the median, dotted.
pub struct Band<'a> {
    /// Its legend entry.
    pub label: String,
    /// What a value read off its median is called.
    pub name: String,
    /// What its legend entry explains.
    pub about: String,
    pub color: RGBColor,
    pub t: &'a [f64],
    /// (low, high) of the outer and the inner band.
    pub outer: (&'a [f64], &'a [f64]),
    pub inner: (&'a [f64], &'a [f64]),
    pub median: &'a [f64],
}

/// One chart panel: lines over time plus horizontal bounds (drawn grey), and the
/// bands of ensembles under the lines.
pub struct Panel<'a> {
    pub title: String,
    pub y_label: String,
    pub lines: Vec<Line<'a>>,
    pub bounds: Vec<f64>,
    pub scale: Scale,
    pub bands: Vec<Band<'a>>,
}

/// The y axis of a panel: its range, and whether values are shown as
/// sgn(y)·log10(1 + |y|) because they span too many orders of magnitude (a run
/// whose Θ̂ or ζ ran away) for a linear axis to show anything.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YAxis {
    pub lo: f64,
    pub hi: f64,
    pub symlog: bool,
}

/// Largest |y| a linear axis is used for.
const LINEAR_LIMIT: f64 = 1e6;

fn symlog(v: f64) -> f64 {
    v.signum() * (1.0 + v.abs()).log10()
}

impl YAxis {
    /// A value as drawn on this axis.
    pub fn map(&self, v: f64) -> f64 {
        if self.symlog {
            symlog(v)
        } else {
            v
        }
    }

    fn contains(&self, v: f64) -> bool {
        (self.lo..=self.hi).contains(&self.map(v))
    }
}

/// How a legend entry is marked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    Solid,
    Dashed,
    /// The note on bounds off the axis: an up and a down arrow.
    Arrows,
    /// A filled block: the colour of a map's cells.
    Block,
    /// A shaded block with a dotted line through it: an ensemble's bands and median.
    Band,
    /// A filled block hatched in the background colour: a map's cells that are
    /// not allowed.
    Hatched,
}

/// One entry of a panel's legend.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    pub label: String,
    pub color: RGBColor,
    pub mark: Mark,
}

/// A legend entry as drawn: its text, what it means, and where it lies in
/// backend pixels (swatch and text), so that a page can explain it in place.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendSpot {
    pub label: String,
    pub about: String,
    pub rect: Rect,
}

/// What the note on bounds off the axis means.
const OFF_SCALE_ABOUT: &str = "The bounds lie outside this axis, which is fitted to the curves: the grey arrows at the plot's right edge point to them. Show bounds puts them on the axis.";

impl Panel<'_> {
    fn finite_values(&self) -> impl Iterator<Item = f64> + '_ {
        let bounds = match self.scale {
            Scale::Bounds => &self.bounds[..],
            Scale::Fit => &[],
        };
        self.lines
            .iter()
            .flat_map(|l| l.y.iter().copied())
            .chain(
                self.bands
                    .iter()
                    .flat_map(|b| b.outer.0.iter().chain(b.outer.1).copied()),
            )
            .chain(bounds.iter().copied())
            .filter(|v| v.is_finite())
    }

    /// The axis that shows every finite value (and, under `Scale::Bounds`, every
    /// bound), padded by 5 %.
    pub fn y_axis(&self) -> YAxis {
        let symlog = self.finite_values().any(|v| v.abs() > LINEAR_LIMIT);
        let axis = YAxis {
            lo: 0.0,
            hi: 0.0,
            symlog,
        };
        let (lo, hi) = self
            .finite_values()
            .map(|v| axis.map(v))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        if !lo.is_finite() {
            return YAxis {
                lo: -1.0,
                hi: 1.0,
                symlog,
            };
        }
        let pad = ((hi - lo) * 0.05).max(1e-9 * hi.abs().max(1.0));
        YAxis {
            lo: lo - pad,
            hi: hi + pad,
            symlog,
        }
    }

    /// The legend: one entry per label, in the lines' order; a pinned run's entry
    /// is dashed and neutral, since its curves take each scheme's colour.
    pub fn legend(&self) -> Vec<LegendEntry> {
        self.legend_lines()
            .map(|line| LegendEntry {
                label: line.label.clone(),
                color: if line.dashed { PIN_LEGEND } else { line.color },
                mark: if line.dashed { Mark::Dashed } else { Mark::Solid },
            })
            .chain(self.bands.iter().map(|b| LegendEntry {
                label: b.label.clone(),
                color: b.color,
                mark: Mark::Band,
            }))
            .collect()
    }

    /// What each entry of [`Panel::legend`] means, in the same order.
    pub fn legend_about(&self) -> Vec<String> {
        self.legend_lines()
            .map(|line| line.about.clone())
            .chain(self.bands.iter().map(|b| b.about.clone()))
            .collect()
    }

    /// The first line of each legend label, in the lines' order.
    fn legend_lines(&self) -> impl Iterator<Item = &Line<'_>> + '_ {
        self.lines
            .iter()
            .enumerate()
            .filter(|&(k, line)| self.lines[..k].iter().all(|l| l.label != line.label))
            .map(|(_, line)| line)
    }

    /// A text alternative for the panel over `t_range`: per line, its value at the
    /// start and the end of the window and its lowest and highest values, with times.
    pub fn describe(&self, t_range: (f64, f64)) -> String {
        let num = crate::text::num;
        let mut out = format!("{}.", self.title);
        for line in &self.lines {
            let n = line.t.len().min(line.y.len());
            let inside: Vec<usize> = (0..n)
                .filter(|&k| line.t[k] >= t_range.0 && line.t[k] <= t_range.1 && line.y[k].is_finite())
                .collect();
            let (Some(&first), Some(&last)) = (inside.first(), inside.last()) else {
                continue;
            };
            let lo = inside
                .iter()
                .copied()
                .min_by(|&a, &b| line.y[a].total_cmp(&line.y[b]))
                .unwrap_or(first);
            let hi = inside
                .iter()
                .copied()
                .max_by(|&a, &b| line.y[a].total_cmp(&line.y[b]))
                .unwrap_or(first);
            let at = |k: usize| format!("{} at {} s", num(line.y[k]), num(line.t[k]));
            out.push_str(&format!(
                " {}: from {} to {}, lowest {}, highest {}.",
                line.name,
                at(first),
                at(last),
                at(lo),
                at(hi)
            ));
        }
        for band in &self.bands {
            let inside: Vec<usize> = (0..band.t.len())
                .filter(|&k| band.t[k] >= t_range.0 && band.t[k] <= t_range.1)
                .collect();
            let (Some(&first), Some(&last)) = (inside.first(), inside.last()) else {
                continue;
            };
            let width = |k: usize| band.outer.1[k] - band.outer.0[k];
            let widest = inside
                .iter()
                .copied()
                .max_by(|&a, &b| width(a).total_cmp(&width(b)))
                .unwrap_or(first);
            out.push_str(&format!(
                " {}: from {} at {} s to {} at {} s; the 5-95 % band is widest at {} s, from {} to {}.",
                band.name,
                num(band.median[first]),
                num(band.t[first]),
                num(band.median[last]),
                num(band.t[last]),
                num(band.t[widest]),
                num(band.outer.0[widest]),
                num(band.outer.1[widest])
            ));
        }
        out
    }

    /// The panel's lines read at `rows` times evenly spread over `t_range` (see
    /// `Line::value_at`): a table a reader can take in.
    pub fn table(&self, t_range: (f64, f64), rows: usize) -> Vec<(f64, Vec<Option<f64>>)> {
        let rows = rows.max(2);
        (0..rows)
            .map(|k| {
                let t = t_range.0 + (t_range.1 - t_range.0) * k as f64 / (rows - 1) as f64;
                (t, self.lines.iter().map(|l| l.value_at(t)).collect())
            })
            .collect()
    }

    /// Each line's label, colour, dash and value at time `t` (see `Line::value_at`).
    pub fn values_at(&self, t: f64) -> Vec<(&Line<'_>, Option<f64>)> {
        self.lines.iter().map(|l| (l, l.value_at(t))).collect()
    }
}

/// A rectangle in backend pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    pub left: i32,
    pub top: i32,
    pub right: i32,
    pub bottom: i32,
}

/// Where a panel's parts landed, in backend pixels: x from `plot.left` to
/// `plot.right` covers the time window `t_range`; the legend lies in `legend`, each
/// of its entries in its `entries` spot.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotArea {
    pub plot: Rect,
    pub legend: Rect,
    pub entries: Vec<LegendSpot>,
    pub t_range: (f64, f64),
}

/// `points` held from each to the next: a corner before every change.
fn staircase(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(2 * points.len());
    for (k, &p) in points.iter().enumerate() {
        if k > 0 {
            out.push((p.0, points[k - 1].1));
        }
        out.push(p);
    }
    out
}

/// A tick label on an axis spanning `span`: the decimals the tick spacing needs
/// (plotters puts about ten ticks on an axis) without trailing zeros, never "-0".
fn tick(v: f64, span: f64) -> String {
    let decimals = (2.0 - (span / 10.0).log10().ceil()).clamp(0.0, 12.0) as usize;
    let text = format!("{v:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        &text
    };
    if text == "-0" {
        "0".into()
    } else {
        text.into()
    }
}

/// Sans-serif text of plotters size `size` in `color`.
pub(super) fn text_style(size: f64, color: RGBColor) -> TextStyle<'static> {
    ("sans-serif", size).into_font().color(&color)
}

/// Places legend items in rows across `width` pixels from `x0`: each item's x and
/// row, the number of rows, the right end of the widest row, and each item's width.
fn layout_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    items: &[String],
    x0: i32,
    width: i32,
) -> (Vec<(i32, i32)>, i32, i32, Vec<i32>) {
    let style = text_style(TEXT_SIZE, BLACK);
    let (mut x, mut row, mut right) = (x0, 0, x0);
    let mut places = Vec::with_capacity(items.len());
    let mut widths = Vec::with_capacity(items.len());
    for label in items {
        let text = area
            .estimate_text_size(label, &style)
            // With room to spare: the native build only estimates text widths.
            .map_or(0, |(w, _)| (f64::from(w) * 1.15) as i32);
        let item = SWATCH + 5 + text;
        if x > x0 && x + item > x0 + width {
            x = x0;
            row += 1;
        }
        places.push((x, row));
        widths.push(item);
        right = right.max(x + item);
        x += item + 16;
    }
    (places, if items.is_empty() { 0 } else { row + 1 }, right, widths)
}

/// Draws `title` centred at the top of `area` and the `legend` in rows below it:
/// the height they take and where the legend lies, in backend pixels.
pub fn draw_head<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    legend: &[LegendEntry],
    theme: &Theme,
) -> Result<(i32, Rect), DrawingAreaErrorKind<DB::ErrorType>> {
    draw_head_entries(area, title, legend, theme).map(|(height, rect, _)| (height, rect))
}

/// [`draw_head`], with where each legend entry lies (swatch and text, one row
/// high), in backend pixels.
fn draw_head_entries<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    legend: &[LegendEntry],
    theme: &Theme,
) -> Result<(i32, Rect, Vec<Rect>), DrawingAreaErrorKind<DB::ErrorType>> {
    let (width, _) = area.dim_in_pixel();
    let (base_x, base_y) = area.get_base_pixel();
    let labels: Vec<String> = legend.iter().map(|e| e.label.clone()).collect();
    let legend_x = MARGIN + Y_LABEL_AREA;
    let (places, rows, legend_right, widths) =
        layout_legend(area, &labels, legend_x, width as i32 - legend_x - MARGIN);
    let title_height = 24;
    let legend_top = MARGIN + title_height;
    area.draw_text(
        title,
        &text_style(TITLE_SIZE, theme.text).pos(Pos::new(HPos::Center, VPos::Top)),
        (width as i32 / 2, MARGIN),
    )?;
    for (entry, &(x, row)) in legend.iter().zip(&places) {
        let y = legend_top + row * LEGEND_ROW + LEGEND_ROW / 2;
        let style = theme.ink(entry.color).stroke_width(2);
        match entry.mark {
            Mark::Solid => area.draw(&PathElement::new(vec![(x, y), (x + SWATCH, y)], style))?,
            Mark::Dashed => area.draw(&DashedPathElement::new(
                vec![(x, y), (x + SWATCH, y)],
                5,
                3,
                style,
            ))?,
            Mark::Block => area.draw(&Rectangle::new(
                [(x, y - 6), (x + SWATCH, y + 6)],
                entry.color.filled(),
            ))?,
            Mark::Band => {
                area.draw(&Rectangle::new(
                    [(x, y - 7), (x + SWATCH, y + 7)],
                    entry.color.mix(OUTER_BAND).filled(),
                ))?;
                area.draw(&Rectangle::new(
                    [(x, y - 4), (x + SWATCH, y + 4)],
                    entry.color.mix(INNER_BAND).filled(),
                ))?;
                area.draw(&DashedPathElement::new(
                    vec![(x, y), (x + SWATCH, y)],
                    2,
                    2,
                    style,
                ))?;
            }
            Mark::Hatched => {
                area.draw(&Rectangle::new(
                    [(x, y - 6), (x + SWATCH, y + 6)],
                    entry.color.filled(),
                ))?;
                for dx in [0, 8, 16] {
                    area.draw(&PathElement::new(
                        vec![(x + dx, y + 6), (x + dx + 6, y - 6)],
                        theme.background.stroke_width(1),
                    ))?;
                }
            }
            Mark::Arrows => {
                let fill = entry.color.filled();
                area.draw(&Polygon::new(
                    vec![(x + 3, y - 1), (x + 9, y - 1), (x + 6, y - 7)],
                    fill,
                ))?;
                area.draw(&Polygon::new(
                    vec![(x + 13, y + 1), (x + 19, y + 1), (x + 16, y + 7)],
                    fill,
                ))?;
            }
        }
        area.draw_text(
            &entry.label,
            &text_style(TEXT_SIZE, theme.text).pos(Pos::new(HPos::Left, VPos::Center)),
            (x + SWATCH + 5, y),
        )?;
    }
    let rect = Rect {
        left: base_x + legend_x,
        top: base_y + legend_top,
        right: base_x + legend_right,
        bottom: base_y + legend_top + rows * LEGEND_ROW,
    };
    let entries = places
        .iter()
        .zip(&widths)
        .map(|(&(x, row), &w)| Rect {
            left: base_x + x,
            top: base_y + legend_top + row * LEGEND_ROW,
            right: base_x + x + w,
            bottom: base_y + legend_top + (row + 1) * LEGEND_ROW,
        })
        .collect();
    Ok((legend_top + rows * LEGEND_ROW + 4, rect, entries))
}

/// Draws `panel` into `area` over the time window `t_range`, on the given y axis
/// or the panel's own: the title, the legend strip below it, then the plot.
pub fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    t_range: (f64, f64),
    y_axis: Option<YAxis>,
    theme: &Theme,
) -> Result<PlotArea, DrawingAreaErrorKind<DB::ErrorType>> {
    let axis = y_axis.unwrap_or_else(|| panel.y_axis());
    let (base_x, base_y) = area.get_base_pixel();

    let mut legend = panel.legend();
    let mut about = panel.legend_about();
    let off_scale: Vec<f64> = panel
        .bounds
        .iter()
        .copied()
        .filter(|&b| !axis.contains(b))
        .collect();
    if !off_scale.is_empty() {
        let text = match off_scale[..] {
            [a, b] if a == -b => format!("±{}", tick(a.abs(), 1e-2)),
            _ => off_scale
                .iter()
                .map(|&b| format!("{}{}", if b > 0.0 { "+" } else { "" }, tick(b, 1e-2)))
                .collect::<Vec<_>>()
                .join(", "),
        };
        legend.push(LegendEntry {
            label: format!("bounds {text} off scale"),
            color: BOUND,
            mark: Mark::Arrows,
        });
        about.push(OFF_SCALE_ABOUT.into());
    }
    let (head, legend_rect, spots) = draw_head_entries(area, &panel.title, &legend, theme)?;
    let entries = legend
        .iter()
        .zip(about)
        .zip(spots)
        .map(|((entry, about), rect)| LegendSpot {
            label: entry.label.clone(),
            about,
            rect,
        })
        .collect();
    let (_, body) = area.split_vertically(head);
    let y_label = if axis.symlog {
        format!("{}, as sgn·log10(1+|·|)", panel.y_label)
    } else {
        panel.y_label.clone()
    };
    let mut chart = ChartBuilder::on(&body)
        .margin(MARGIN as u32)
        .margin_top(0)
        .margin_right(RIGHT_MARGIN as u32)
        .x_label_area_size(X_LABEL_AREA as u32)
        .y_label_area_size(Y_LABEL_AREA as u32)
        .build_cartesian_2d(t_range.0..t_range.1, axis.lo..axis.hi)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(y_label)
        .label_style(text_style(TEXT_SIZE, theme.text))
        .x_label_formatter(&|t| tick(*t, t_range.1 - t_range.0))
        .y_label_formatter(&|v| tick(*v, axis.hi - axis.lo))
        .axis_desc_style(text_style(TEXT_SIZE, theme.text))
        .axis_style(theme.text)
        .bold_line_style(theme.grid)
        .max_light_lines(2)
        .light_line_style(theme.fine_grid)
        .draw()?;
    for &b in panel.bounds.iter().filter(|&&b| axis.contains(b)) {
        let b = axis.map(b);
        chart.draw_series(LineSeries::new(
            [(t_range.0, b), (t_range.1, b)],
            BOUND.stroke_width(1),
        ))?;
    }
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let width = (xs.end - xs.start).max(1) as usize;
    let drawn = |t: &[f64], y: &[f64]| -> Vec<(f64, f64)> {
        decimate(t, y, t_range, width)
            .into_iter()
            .map(|(t, y)| (t, axis.map(y)))
            .collect()
    };
    for band in &panel.bands {
        for ((lo, hi), opacity) in [(band.outer, OUTER_BAND), (band.inner, INNER_BAND)] {
            let mut outline = drawn(band.t, hi);
            outline.extend(drawn(band.t, lo).into_iter().rev());
            if outline.len() > 2 {
                chart.draw_series(std::iter::once(Polygon::new(
                    outline,
                    band.color.mix(opacity).filled(),
                )))?;
            }
        }
    }
    for band in &panel.bands {
        chart.draw_series(DashedLineSeries::new(
            drawn(band.t, band.median),
            2,
            3,
            band.color.stroke_width(2),
        ))?;
    }
    for line in &panel.lines {
        let points: Vec<(f64, f64)> = decimate(line.t, line.y, t_range, (xs.end - xs.start).max(1) as usize)
            .into_iter()
            .map(|(t, y)| (t, axis.map(y)))
            .collect();
        let points = if line.steps { staircase(&points) } else { points };
        let style = theme.ink(line.color).stroke_width(1);
        if line.dashed {
            chart.draw_series(DashedLineSeries::new(points, 6, 4, style))?;
        } else {
            chart.draw_series(LineSeries::new(points, style))?;
        }
    }
    // An arrow at the plot's right end for each bound above or below the axis.
    for &b in &off_scale {
        let x = xs.end - base_x - 8;
        let (tip, foot) = if axis.map(b) > axis.hi {
            (ys.start - base_y + 1, ys.start - base_y + 8)
        } else {
            (ys.end - base_y - 1, ys.end - base_y - 8)
        };
        area.draw(&Polygon::new(
            vec![(x - 4, foot), (x + 4, foot), (x, tip)],
            BOUND.filled(),
        ))?;
    }
    Ok(PlotArea {
        plot: Rect {
            left: xs.start,
            top: ys.start,
            right: xs.end,
            bottom: ys.end,
        },
        legend: legend_rect,
        entries,
        t_range,
    })
}

/// Draws panels stacked top to bottom.
pub fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[Panel],
    t_range: (f64, f64),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&Theme::LIGHT.background)?;
    for (area, panel) in root.split_evenly((panels.len().max(1), 1)).iter().zip(panels) {
        draw_panel(area, panel, t_range, None, &Theme::LIGHT)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_the_extremes_of_every_column_in_time_order() {
        let t: Vec<f64> = (0..10_000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| (40.0 * t).sin() + if (t - 4.2).abs() < 5e-4 { 5.0 } else { 0.0 })
            .collect();
        let points = decimate(&t, &y, (0.0, 10.0), 200);
        assert!(
            points.len() <= 4 * 200 + 2 && points.len() > 200,
            "{} points",
            points.len()
        );
        assert!(points.windows(2).all(|w| w[0].0 < w[1].0), "time order");
        assert_eq!(points.first(), Some(&(0.0, y[0])));
        assert_eq!(points.last(), Some(&(t[9999], y[9999])));
        let peak = points.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        assert_eq!(
            peak,
            y.iter().copied().fold(f64::MIN, f64::max),
            "a one-sample spike survives"
        );
        let short = decimate(&t[..100], &y[..100], (0.0, 0.1), 200);
        assert_eq!(short.len(), 100, "few points are kept as they are");
    }

    #[test]
    fn tick_labels_have_the_decimals_the_spacing_needs_and_no_negative_zero() {
        assert_eq!(tick(35.0, 40.0), "35");
        assert_eq!(tick(0.15, 0.3), "0.15");
        assert_eq!(tick(-1e-17, 0.3), "0");
        assert_eq!(tick(-0.05, 0.3), "-0.05");
        assert_eq!(tick(2.5e-5, 1e-4), "0.000025");
    }

    #[test]
    fn a_staircase_holds_each_value_until_the_next() {
        let held = staircase(&[(0.0, 1.0), (1.0, 3.0), (2.0, 2.0)]);
        assert_eq!(
            held,
            vec![(0.0, 1.0), (1.0, 1.0), (1.0, 3.0), (2.0, 3.0), (2.0, 2.0)]
        );
    }

    #[test]
    fn a_line_is_read_at_its_nearest_sample_and_not_past_its_end() {
        let t = [0.0, 0.1, 0.2, 0.3];
        let y = [1.0, 2.0, f64::NAN, 4.0];
        let line = Line {
            label: "x".into(),
            about: String::new(),
            name: "x".into(),
            color: BLACK,
            dashed: false,
            steps: false,
            t: &t,
            y: &y,
        };
        assert_eq!(line.value_at(0.04), Some(1.0));
        assert_eq!(line.value_at(0.06), Some(2.0));
        assert_eq!(line.value_at(0.21), None, "not finite");
        assert_eq!(line.value_at(0.34), Some(4.0), "within half a sample of the end");
        assert_eq!(line.value_at(0.36), None, "past the end");
    }

    #[test]
    fn the_text_alternative_and_the_table_read_the_lines() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let y = [0.5, -2.0, 4.0, 1.0];
        let panel = Panel {
            title: "Signal".into(),
            y_label: "y".into(),
            lines: vec![Line {
                label: "A".into(),
                about: String::new(),
                name: "A".into(),
                color: BLACK,
                dashed: false,
                steps: false,
                t: &t,
                y: &y,
            }],
            bounds: vec![],
            scale: Scale::Fit,
            bands: Vec::new(),
        };
        assert_eq!(
            panel.describe((0.0, 3.0)),
            "Signal. A: from 0.5000 at 0 s to 1.0000 at 3.0000 s, lowest -2.0000 at 1.0000 s, highest 4.0000 at 2.0000 s."
        );
        assert!(panel
            .describe((1.5, 2.5))
            .contains("from 4.0000 at 2.0000 s to 4.0000 at 2.0000 s"));
        let table = panel.table((0.0, 3.0), 4);
        assert_eq!(table.len(), 4);
        assert_eq!(table[2], (2.0, vec![Some(4.0)]));
    }

    #[test]
    fn fitting_leaves_bounds_out_of_the_axis_and_showing_them_puts_them_in() {
        let t = [0.0, 1.0];
        let y = [-0.1, 0.1];
        let mut panel = Panel {
            title: "e".into(),
            y_label: "e".into(),
            lines: vec![Line {
                label: "x".into(),
                about: String::new(),
                name: "x".into(),
                color: BLACK,
                dashed: false,
                steps: false,
                t: &t,
                y: &y,
            }],
            bounds: vec![1.2, -1.2],
            scale: Scale::Fit,
            bands: Vec::new(),
        };
        let fit = panel.y_axis();
        assert!(fit.hi < 0.2 && fit.lo > -0.2, "{fit:?}");
        panel.scale = Scale::Bounds;
        let shown = panel.y_axis();
        assert!(shown.hi > 1.2 && shown.lo < -1.2, "{shown:?}");
    }
}
