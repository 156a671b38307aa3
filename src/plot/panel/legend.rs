//! The head strip above a chart's plot: its title, and its legend in rows (never
//! over the data), with where each entry landed so a page can explain it in place.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::{tick, BOUND, MARGIN, Y_LABEL_AREA};
use super::{Line, Panel, Rect, INNER_BAND, OUTER_BAND};
use crate::plot::theme::{text_style, NOT_RUN_OPACITY, TEXT_SIZE, TITLE_SIZE};
use crate::plot::{DrawResult, Theme};

/// Height of one legend row and the width of a legend swatch, in pixels.
const LEGEND_ROW: i32 = 18;
/// Height of one legend row of a run's chart, whose entries the page covers with
/// hotspots: 24 pixels, so that each is a target a finger can take without
/// touching the next row's (WCAG 2.5.8).
const TOUCH_ROW: i32 = 24;
const SWATCH: i32 = 22;
/// The colour of a pinned run's legend entry (its curves keep their scheme's colour).
const PIN_LEGEND: RGBColor = RGBColor(90, 90, 90);
/// What the note on bounds off the axis means.
const OFF_SCALE_ABOUT: &str = "The bounds lie outside this axis, which is fitted to the curves: the grey arrows at the plot's right edge point to them. Show bounds puts them on the axis.";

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
    /// A faded block outlined in the grid's colour: a map's cells not run yet.
    Faded,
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

impl Panel<'_> {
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
}

/// The legend note on the bounds `off_scale` that lie off the axis, if any.
fn off_scale_entry(off_scale: &[f64]) -> Option<LegendEntry> {
    let text = match off_scale[..] {
        [] => return None,
        [a, b] if a == -b => format!("±{}", tick(a.abs(), 1e-2)),
        _ => off_scale
            .iter()
            .map(|&b| format!("{}{}", if b > 0.0 { "+" } else { "" }, tick(b, 1e-2)))
            .collect::<Vec<_>>()
            .join(", "),
    };
    Some(LegendEntry {
        label: format!("bounds {text} off scale"),
        color: BOUND,
        mark: Mark::Arrows,
    })
}

/// Draws the head of `panel` into `area`: its title and its legend, with the note
/// on the bounds `off_scale` last. Returns the height they take, where the legend
/// lies and each entry as drawn, in backend pixels.
pub(super) fn draw_panel_head<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    off_scale: &[f64],
    theme: &Theme,
) -> Result<(i32, Rect, Vec<LegendSpot>), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut legend = panel.legend();
    let mut about = panel.legend_about();
    if let Some(note) = off_scale_entry(off_scale) {
        legend.push(note);
        about.push(OFF_SCALE_ABOUT.into());
    }
    let (head, legend_rect, rects) = draw_head_entries(area, &panel.title, &legend, theme, TOUCH_ROW)?;
    let spots = legend
        .into_iter()
        .zip(about)
        .zip(rects)
        .map(|((entry, about), rect)| LegendSpot {
            label: entry.label,
            about,
            rect,
        })
        .collect();
    Ok((head, legend_rect, spots))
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
    draw_head_entries(area, title, legend, theme, LEGEND_ROW).map(|(height, rect, _)| (height, rect))
}

/// [`draw_head`] with legend rows `row_height` pixels high, and where each legend entry
/// lies (swatch and text, one row high), in backend pixels.
fn draw_head_entries<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    legend: &[LegendEntry],
    theme: &Theme,
    row_height: i32,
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
        let y = legend_top + row * row_height + row_height / 2;
        draw_swatch(area, entry, (x, y), theme)?;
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
        bottom: base_y + legend_top + rows * row_height,
    };
    let entries = places
        .iter()
        .zip(&widths)
        .map(|(&(x, row), &w)| Rect {
            left: base_x + x,
            top: base_y + legend_top + row * row_height,
            right: base_x + x + w,
            bottom: base_y + legend_top + (row + 1) * row_height,
        })
        .collect();
    Ok((legend_top + rows * row_height + 4, rect, entries))
}

/// The swatch of `entry` with its left end at `(x, y)`, the middle of its row.
fn draw_swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entry: &LegendEntry,
    (x, y): (i32, i32),
    theme: &Theme,
) -> DrawResult<DB> {
    let style = theme.ink(entry.color).stroke_width(2);
    match entry.mark {
        Mark::Solid => area.draw(&PathElement::new(vec![(x, y), (x + SWATCH, y)], style)),
        Mark::Dashed => area.draw(&DashedPathElement::new(
            vec![(x, y), (x + SWATCH, y)],
            5,
            3,
            style,
        )),
        Mark::Block => area.draw(&Rectangle::new(
            [(x, y - 6), (x + SWATCH, y + 6)],
            entry.color.filled(),
        )),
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
            ))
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
            Ok(())
        }
        Mark::Faded => {
            area.draw(&Rectangle::new(
                [(x, y - 6), (x + SWATCH, y + 6)],
                entry.color.mix(NOT_RUN_OPACITY).filled(),
            ))?;
            area.draw(&Rectangle::new(
                [(x, y - 6), (x + SWATCH, y + 6)],
                theme.grid.stroke_width(1),
            ))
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
            ))
        }
    }
}
