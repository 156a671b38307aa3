//! From samples to the points a chart draws: the min/max decimation that keeps a
//! chart's cost independent of the horizon, and the staircase of a signal held
//! between samples.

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

/// `points` held from each to the next: a corner before every change.
pub(super) fn staircase(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(2 * points.len());
    for (k, &p) in points.iter().enumerate() {
        if k > 0 {
            out.push((p.0, points[k - 1].1));
        }
        out.push(p);
    }
    out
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
    fn a_staircase_holds_each_value_until_the_next() {
        let held = staircase(&[(0.0, 1.0), (1.0, 3.0), (2.0, 2.0)]);
        assert_eq!(
            held,
            vec![(0.0, 1.0), (1.0, 1.0), (1.0, 3.0), (2.0, 3.0), (2.0, 2.0)]
        );
    }
}
