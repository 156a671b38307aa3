//! A panel read in words and numbers, for readers who do not see the chart: the
//! text alternative over a window, a table of the lines at even times, and the
//! lines' values at one time.

use super::{Band, Line, Panel};
use crate::text::num;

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

    /// The sentence on the line over `t_range`: its value at the start and the end
    /// of the window and its lowest and highest values, with times; None when no
    /// finite sample lies in the window.
    fn describe(&self, t_range: (f64, f64)) -> Option<String> {
        let n = self.t.len().min(self.y.len());
        let inside: Vec<usize> = (0..n)
            .filter(|&k| self.t[k] >= t_range.0 && self.t[k] <= t_range.1 && self.y[k].is_finite())
            .collect();
        let (&first, &last) = (inside.first()?, inside.last()?);
        let lo = inside
            .iter()
            .copied()
            .min_by(|&a, &b| self.y[a].total_cmp(&self.y[b]))
            .unwrap_or(first);
        let hi = inside
            .iter()
            .copied()
            .max_by(|&a, &b| self.y[a].total_cmp(&self.y[b]))
            .unwrap_or(first);
        let at = |k: usize| format!("{} at {} s", num(self.y[k]), num(self.t[k]));
        Some(format!(
            " {}: from {} to {}, lowest {}, highest {}.",
            self.name,
            at(first),
            at(last),
            at(lo),
            at(hi)
        ))
    }
}

impl Band<'_> {
    /// The sentence on the band over `t_range`: its median at the start and the end
    /// of the window, and where its 5-95 % band is widest; None when no sample lies
    /// in the window.
    fn describe(&self, t_range: (f64, f64)) -> Option<String> {
        let inside: Vec<usize> = (0..self.t.len())
            .filter(|&k| self.t[k] >= t_range.0 && self.t[k] <= t_range.1)
            .collect();
        let (&first, &last) = (inside.first()?, inside.last()?);
        let width = |k: usize| self.outer.1[k] - self.outer.0[k];
        let widest = inside
            .iter()
            .copied()
            .max_by(|&a, &b| width(a).total_cmp(&width(b)))
            .unwrap_or(first);
        Some(format!(
            " {}: from {} at {} s to {} at {} s; the 5-95 % band is widest at {} s, from {} to {}.",
            self.name,
            num(self.median[first]),
            num(self.t[first]),
            num(self.median[last]),
            num(self.t[last]),
            num(self.t[widest]),
            num(self.outer.0[widest]),
            num(self.outer.1[widest])
        ))
    }
}

impl Panel<'_> {
    /// A text alternative for the panel over `t_range`: per line, its value at the
    /// start and the end of the window and its lowest and highest values, with times.
    pub fn describe(&self, t_range: (f64, f64)) -> String {
        let mut out = format!("{}.", self.title);
        for sentence in self.lines.iter().filter_map(|line| line.describe(t_range)) {
            out.push_str(&sentence);
        }
        for sentence in self.bands.iter().filter_map(|band| band.describe(t_range)) {
            out.push_str(&sentence);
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

#[cfg(test)]
mod tests {
    use plotters::prelude::BLACK;

    use super::super::Scale;
    use super::*;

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
}
