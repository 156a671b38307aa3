//! Pointwise quantile bands of an ensemble's traces on the output grid: min, 5, 25,
//! 50, 75, 95 % and max of q, e1 and τ per degree of freedom (the band signals).
//!
//! A run is present at grid point i when its trace's row i is that grid point and
//! every band value there is finite; it drops out at its first row that is not
//! (a stopped run's trace ends with the state it stopped on, off the grid). The
//! bands at a point are over the runs present there, whose count is the `n` column.
//!
//! Memory is bounded by the grid, not by the traces: the reducer keeps, per band
//! signal and grid point, the run values themselves for ensembles of at most
//! [`EXACT_MAX`] runs (exact quantiles, at most 1.6 kB per point and signal), and
//! above that one P² estimator per quantile (Jain & Chlamtac, 1985; 480 B per point
//! and signal, whatever the number of runs). P² depends on the order the runs come
//! in: feed them in member order for the same bytes.

use std::fmt::Write;

use crate::scenario::Scenario;
use crate::sim::trace::Trace;

/// The quantiles reported between min and max.
pub const QUANTILES: [f64; 5] = [0.05, 0.25, 0.5, 0.75, 0.95];
/// Column suffixes: min, the quantiles, max.
const SUFFIXES: [&str; 7] = ["min", "p5", "p25", "p50", "p75", "p95", "max"];
/// Most runs per scheme whose bands are exact; larger ensembles use P².
pub const EXACT_MAX: u64 = 200;
/// The band signals, as [`Trace::columns`] names them (stem, then the DOF from 1).
const STEMS: [&str; 3] = ["q", "e1_", "tau"];

/// The output grid of a scenario's runs and the names of the band signals.
#[derive(Clone, Debug, PartialEq)]
pub struct BandGrid {
    t: Vec<f64>,
    names: Vec<String>,
}

/// The band signals of one run at the grid points it is present at.
#[derive(Clone, Debug, PartialEq)]
pub struct BandTrace {
    /// Per band signal, the values at grid points 0, 1, … while present.
    values: Vec<Vec<f64>>,
}

/// One band signal over time: per grid point with a run present, the runs
/// present and min, the [`QUANTILES`] and max.
#[derive(Clone, Debug, PartialEq)]
pub struct BandSeries {
    pub t: Vec<f64>,
    pub n: Vec<u64>,
    /// Min, p5, p25, p50, p75, p95, max, each over `t`.
    pub values: [Vec<f64>; 7],
}

impl BandGrid {
    /// The times at which a run of `s` records its trace: the step points n t_f / N
    /// every out_dt, and t_f (as the simulator computes them, continuous or digital).
    pub fn of(s: &Scenario) -> Self {
        let sim = &s.sim;
        let (steps, every, last) = if s.digital.is_off() {
            let steps = sim.steps();
            (steps, sim.output_every(), steps as f64 * sim.t_f / steps as f64)
        } else {
            let h = s.digital.ts / s.digital.plant_steps(sim.dt) as f64;
            let every = ((sim.out_dt / h).round() as u64).max(1);
            ((sim.t_f / h).round() as u64, every, sim.t_f)
        };
        let mut t: Vec<f64> = (0..steps)
            .step_by(every as usize)
            .map(|n| n as f64 * sim.t_f / steps as f64)
            .collect();
        t.push(last);
        let names = STEMS
            .iter()
            .flat_map(|stem| (1..=s.dofs()).map(move |i| format!("{stem}{i}")))
            .collect();
        Self { t, names }
    }

    /// The grid times.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// What the bands keep of `trace`.
    pub fn take(&self, trace: &Trace) -> BandTrace {
        let columns = trace.columns();
        let signals: Vec<&[f64]> = self
            .names
            .iter()
            .map(|name| columns.iter().find(|c| &c.0 == name).map_or(&[][..], |c| c.1))
            .collect();
        let present = (0..self.t.len().min(trace.len()))
            .take_while(|&i| {
                trace.t[i] == self.t[i] && signals.iter().all(|s| s.get(i).is_some_and(|v| v.is_finite()))
            })
            .count();
        BandTrace {
            values: signals.iter().map(|s| s[..present].to_vec()).collect(),
        }
    }
}

impl BandTrace {
    /// Appends the trace to `out` as bytes: the number of signals and of points
    /// (u32 each), then the values signal by signal (f64), all little-endian. A
    /// sharded ensemble carries its runs' band signals so in this form.
    pub fn encode(&self, out: &mut Vec<u8>) {
        let points = self.values.first().map_or(0, Vec::len);
        out.extend((self.values.len() as u32).to_le_bytes());
        out.extend((points as u32).to_le_bytes());
        for v in self.values.iter().flatten() {
            out.extend(v.to_le_bytes());
        }
    }

    /// Reads one trace [`BandTrace::encode`] wrote from the front of `bytes`,
    /// leaving the rest; None when they hold no whole trace.
    pub fn decode(bytes: &mut &[u8]) -> Option<BandTrace> {
        let mut take = |n: usize| {
            let (head, rest) = bytes.split_at_checked(n)?;
            *bytes = rest;
            Some(head)
        };
        let mut count = || take(4).map(|b| u32::from_le_bytes(b.try_into().expect("four bytes")) as usize);
        let (signals, points) = (count()?, count()?);
        let mut values = Vec::with_capacity(signals);
        for _ in 0..signals {
            let raw = take(points.checked_mul(8)?)?;
            values.push(
                raw.chunks_exact(8)
                    .map(|b| f64::from_le_bytes(b.try_into().expect("eight bytes")))
                    .collect(),
            );
        }
        Some(BandTrace { values })
    }
}

/// The bands of one scheme's runs, filled one run at a time.
#[derive(Clone, Debug)]
pub struct Bands {
    grid: BandGrid,
    /// Runs present at each grid point.
    counts: Vec<u64>,
    /// Per band signal and grid point (signal-major).
    cells: Cells,
}

#[derive(Clone, Debug)]
enum Cells {
    Exact(Vec<Vec<f64>>),
    Streaming(Vec<[P2; 5]>),
}

impl Bands {
    /// Empty bands on `grid` for an ensemble of `runs` runs: exact up to
    /// [`EXACT_MAX`], P² estimates above.
    pub fn new(grid: &BandGrid, runs: u64) -> Self {
        let size = grid.names.len() * grid.t.len();
        let cells = if runs <= EXACT_MAX {
            Cells::Exact(vec![Vec::new(); size])
        } else {
            Cells::Streaming(vec![QUANTILES.map(P2::new); size])
        };
        Self {
            grid: grid.clone(),
            counts: vec![0; grid.t.len()],
            cells,
        }
    }

    /// Whether the quantiles are exact (else P² estimates).
    pub fn is_exact(&self) -> bool {
        matches!(self.cells, Cells::Exact(_))
    }

    /// Adds one run.
    pub fn add(&mut self, run: &BandTrace) {
        let points = self.grid.t.len();
        for (s, values) in run.values.iter().enumerate() {
            for (i, &v) in values.iter().enumerate() {
                match &mut self.cells {
                    Cells::Exact(cells) => cells[s * points + i].push(v),
                    Cells::Streaming(cells) => cells[s * points + i].iter_mut().for_each(|q| q.add(v)),
                }
            }
        }
        if let Some(values) = run.values.first() {
            self.counts[..values.len()].iter_mut().for_each(|n| *n += 1);
        }
    }

    /// Min, the [`QUANTILES`] and max of band signal `s` at grid point `i`; None
    /// when no run is present there.
    fn row(&self, s: usize, i: usize) -> Option<[f64; 7]> {
        let cell = s * self.grid.t.len() + i;
        match &self.cells {
            Cells::Exact(cells) => {
                let mut v = cells[cell].clone();
                v.sort_by(f64::total_cmp);
                let (&min, &max) = (v.first()?, v.last()?);
                let q = QUANTILES.map(|p| quantile(&v, p));
                Some([min, q[0], q[1], q[2], q[3], q[4], max])
            }
            Cells::Streaming(cells) => {
                let [a, b, c, d, e] = &cells[cell];
                let (min, max) = a.range()?;
                Some([min, a.value(), b.value(), c.value(), d.value(), e.value(), max])
            }
        }
    }

    /// The runs the bands are over (those present at the first grid point).
    pub fn runs(&self) -> u64 {
        self.counts.first().copied().unwrap_or(0)
    }

    /// Band signal `name` (`q1`, `e1_2`, `tau1`, …) at the grid points with a run
    /// present: what a chart draws. None for a name the grid does not have.
    pub fn series(&self, name: &str) -> Option<BandSeries> {
        let s = self.grid.names.iter().position(|n| n == name)?;
        let points = self.counts.iter().take_while(|&&n| n > 0).count();
        let mut out = BandSeries {
            t: self.grid.t[..points].to_vec(),
            n: self.counts[..points].to_vec(),
            values: std::array::from_fn(|_| Vec::with_capacity(points)),
        };
        for i in 0..points {
            let row = self.row(s, i).expect("a run is present");
            for (column, v) in out.values.iter_mut().zip(row) {
                column.push(v);
            }
        }
        Some(out)
    }

    /// `bands-<scheme>.csv`: t, n, then `<signal>_min`, `_p5`, `_p25`, `_p50`,
    /// `_p75`, `_p95`, `_max` per band signal, one row per grid point up to the last
    /// one with a run present.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("t,n");
        for name in &self.grid.names {
            for suffix in SUFFIXES {
                let _ = write!(out, ",{name}_{suffix}");
            }
        }
        out.push('\n');
        for (i, (&t, &n)) in self.grid.t.iter().zip(&self.counts).enumerate() {
            if n == 0 {
                break;
            }
            let _ = write!(out, "{t},{n}");
            for s in 0..self.grid.names.len() {
                for v in self.row(s, i).into_iter().flatten() {
                    let _ = write!(out, ",{v}");
                }
            }
            out.push('\n');
        }
        out
    }
}

/// The p-quantile of sorted values, interpolated linearly between the order
/// statistics at (n - 1)p (Hyndman & Fan's type 7): the median of an even count is
/// the mean of the two middle values.
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// The P² estimate of one quantile: five markers whose heights follow the min, the
/// p/2, p, (1 + p)/2 quantiles and the max, moved by piecewise-parabolic steps.
/// Exact while it has seen fewer than five values.
#[derive(Clone, Copy, Debug)]
pub struct P2 {
    p: f64,
    count: u64,
    /// Marker heights (the first values seen, until there are five).
    q: [f64; 5],
    /// Marker positions, counted from 1.
    n: [f64; 5],
}

impl P2 {
    pub fn new(p: f64) -> Self {
        Self {
            p,
            count: 0,
            q: [0.0; 5],
            n: [1.0, 2.0, 3.0, 4.0, 5.0],
        }
    }

    pub fn add(&mut self, x: f64) {
        let (q, n) = (&mut self.q, &mut self.n);
        if self.count < 5 {
            q[self.count as usize] = x;
            self.count += 1;
            if self.count == 5 {
                q.sort_by(f64::total_cmp);
            }
            return;
        }
        self.count += 1;
        let k = if x < q[0] {
            q[0] = x;
            0
        } else if x >= q[4] {
            q[4] = x;
            3
        } else {
            (0..4).find(|&i| x < q[i + 1]).unwrap_or(3)
        };
        n[k + 1..].iter_mut().for_each(|n| *n += 1.0);
        let p = self.p;
        let step = [0.0, p / 2.0, p, (1.0 + p) / 2.0, 1.0];
        for i in 1..4 {
            // Where marker i should be after `count` values.
            let desired = 1.0 + (self.count - 1) as f64 * step[i];
            let d = desired - n[i];
            if (d >= 1.0 && n[i + 1] - n[i] > 1.0) || (d <= -1.0 && n[i - 1] - n[i] < -1.0) {
                let d = d.signum();
                let parabolic = q[i]
                    + d / (n[i + 1] - n[i - 1])
                        * ((n[i] - n[i - 1] + d) * (q[i + 1] - q[i]) / (n[i + 1] - n[i])
                            + (n[i + 1] - n[i] - d) * (q[i] - q[i - 1]) / (n[i] - n[i - 1]));
                q[i] = if q[i - 1] < parabolic && parabolic < q[i + 1] {
                    parabolic
                } else {
                    let j = if d > 0.0 { i + 1 } else { i - 1 };
                    q[i] + d * (q[j] - q[i]) / (n[j] - n[i])
                };
                n[i] += d;
            }
        }
    }

    /// The values seen so far while fewer than five, sorted.
    fn first(&self) -> Vec<f64> {
        let mut v = self.q[..self.count.min(5) as usize].to_vec();
        v.sort_by(f64::total_cmp);
        v
    }

    /// The estimate of the p-quantile (NaN before any value).
    pub fn value(&self) -> f64 {
        match self.count {
            0 => f64::NAN,
            1..=4 => quantile(&self.first(), self.p),
            _ => self.q[2],
        }
    }

    /// The exact min and max seen; None before any value.
    pub fn range(&self) -> Option<(f64, f64)> {
        if self.count < 5 {
            let v = self.first();
            return Some((*v.first()?, *v.last()?));
        }
        Some((self.q[0], self.q[4]))
    }
}
