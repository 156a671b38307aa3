//! One scheme's curve of a chart as the "what to look for" line reads it: its
//! samples inside the time window, the column it is measured against, and how its
//! run ended; with the numbers the sentences take from it.

use super::RunEnd;
use crate::scheme::Scheme;
use crate::sim::{Curves, Signal, Status};

/// One scheme's curve of a chart as the "what to look for" line reads it: the
/// samples inside the time window, and how its run ended if it stopped.
pub(super) struct Seen<'a> {
    pub(super) label: &'static str,
    pub(super) scheme: Scheme,
    pub(super) t: &'a [f64],
    pub(super) y: &'a [f64],
    /// The reference (tracking) or the error (for the gap to it), same samples.
    pub(super) other: &'a [f64],
    /// How the run ended, when it stopped before the horizon.
    pub(super) stop: Option<Status>,
    pub(super) end: Option<&'a RunEnd>,
}

impl<'a> Seen<'a> {
    /// The curve of `signal` in `curves` inside `t_range`, with its run's end if
    /// `ends` has it.
    pub(super) fn of(
        curves: &Curves<'a>,
        signal: Signal,
        ends: &'a [(Scheme, RunEnd)],
        t_range: (f64, f64),
    ) -> Seen<'a> {
        let trace = curves.trace;
        let (y, other): (&[f64], &[f64]) = match signal {
            Signal::Tracking(i) => (&trace.q[i], &trace.e1[i]),
            Signal::Error(i) => (&trace.e1[i], &[]),
            Signal::Torque(i) => (&trace.tau[i], &[]),
            Signal::Estimate => (&trace.theta_hat, &[]),
            Signal::Zeta => (&trace.zeta, &[]),
            Signal::NZeta => (&trace.n_zeta, &[]),
        };
        let (t, y) = inside(&trace.t, y, t_range);
        let start = t
            .first()
            .map_or(0, |&first| trace.t.partition_point(|&x| x < first));
        let other = other.get(start..start + t.len()).unwrap_or(&[]);
        let end = ends.iter().find(|(s, _)| *s == curves.scheme).map(|(_, e)| e);
        Seen {
            label: curves.scheme.label(),
            scheme: curves.scheme,
            t,
            y,
            other,
            stop: end.map(|e| e.status).filter(|st| *st != Status::Ok),
            end,
        }
    }

    pub(super) fn values(&self) -> impl Iterator<Item = f64> + '_ {
        self.y.iter().copied().filter(|v| v.is_finite())
    }

    pub(super) fn has_data(&self) -> bool {
        self.values().next().is_some()
    }

    pub(super) fn max_abs(&self) -> f64 {
        self.values().fold(0.0, |m, v| m.max(v.abs()))
    }

    pub(super) fn range(&self) -> (f64, f64) {
        self.values()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
    }

    pub(super) fn first(&self) -> f64 {
        self.values().next().unwrap_or(0.0)
    }

    pub(super) fn last(&self) -> f64 {
        self.values().last().unwrap_or(0.0)
    }

    /// The largest |value| of `of` (the curve's or the other column) from `from` on.
    pub(super) fn tail_max_abs(&self, of: &[f64], from: f64) -> Option<f64> {
        self.t
            .iter()
            .zip(of)
            .filter(|&(&t, v)| t >= from && v.is_finite())
            .map(|(_, v)| v.abs())
            .reduce(f64::max)
    }

    /// Σ |Δy| per second over the samples in the window: the variation the chart
    /// can show.
    pub(super) fn sampled_variation(&self) -> f64 {
        let span = match (self.t.first(), self.t.last()) {
            (Some(a), Some(b)) if b > a => b - a,
            _ => return 0.0,
        };
        let total: f64 = self
            .y
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .filter(|v| v.is_finite())
            .sum();
        total / span
    }

    /// Whether the curve moves by at most 5 % of its range over the window from
    /// `from` on: it has levelled off.
    pub(super) fn settled(&self, from: f64) -> bool {
        let (lo, hi) = self.range();
        let tail: Vec<f64> = self
            .t
            .iter()
            .zip(self.y)
            .filter(|&(&t, v)| t >= from && v.is_finite())
            .map(|(_, &v)| v)
            .collect();
        let (a, b) = tail
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        tail.is_empty() || b - a <= 0.05 * (hi - lo)
    }
}

/// The samples of `t` and `y` inside `range`.
fn inside<'a>(t: &'a [f64], y: &'a [f64], range: (f64, f64)) -> (&'a [f64], &'a [f64]) {
    let n = t.len().min(y.len());
    let a = t[..n].partition_point(|&x| x < range.0);
    let b = t[..n].partition_point(|&x| x <= range.1).max(a);
    (&t[a..b], &y[a..b])
}
