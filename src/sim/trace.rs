//! Named trajectories on the output grid, struct of arrays: the one result type
//! that charts, CSV export and the JS boundary all read. Per-DOF signals hold one
//! column per degree of freedom, named with the degree of freedom counted from 1
//! (`q1`, `q2`, …, `e1_1`, `e1_2`, …).

use serde::Serialize;

use super::Sample;

/// Signals of one run on the output grid (plus the last state reached).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Trace {
    pub t: Vec<f64>,
    pub q: Vec<Vec<f64>>,
    pub qd: Vec<Vec<f64>>,
    pub e1: Vec<Vec<f64>>,
    pub e2: Vec<Vec<f64>>,
    pub chi: Vec<Vec<f64>>,
    pub tau_c: Vec<Vec<f64>>,
    pub tau: Vec<Vec<f64>>,
    pub taud: Vec<Vec<f64>>,
    /// Θ̂ / θ̂, or ||Ŵ|| for the sliding-mode law.
    pub theta_hat: Vec<f64>,
    /// ζ; empty for a scheme without a Nussbaum gain.
    pub zeta: Vec<f64>,
    /// N(ζ); empty for a scheme without a Nussbaum gain.
    pub n_zeta: Vec<f64>,
    /// η of the neuroadaptive law; empty without a Nussbaum gain.
    pub eta: Vec<f64>,
    /// ς of the neuroadaptive law; empty without a Nussbaum gain.
    pub varsigma: Vec<f64>,
}

/// Where a trace keeps one per-DOF signal.
type PerDof = fn(&Trace) -> &Vec<Vec<f64>>;

/// The per-DOF signals: CSV stem, and where the trace keeps them.
const PER_DOF: [(&str, PerDof); 8] = [
    ("q", |t| &t.q),
    ("qd", |t| &t.qd),
    ("e1_", |t| &t.e1),
    ("e2_", |t| &t.e2),
    ("chi", |t| &t.chi),
    ("tau_c", |t| &t.tau_c),
    ("tau", |t| &t.tau),
    ("taud", |t| &t.taud),
];

impl Trace {
    /// An empty trace of a plant with `dofs` degrees of freedom, with room for
    /// `points` samples.
    pub fn with_capacity(points: usize, dofs: usize) -> Self {
        let v = || Vec::with_capacity(points);
        let per_dof = || (0..dofs).map(|_| v()).collect::<Vec<_>>();
        Self {
            t: v(),
            q: per_dof(),
            qd: per_dof(),
            e1: per_dof(),
            e2: per_dof(),
            chi: per_dof(),
            tau_c: per_dof(),
            tau: per_dof(),
            taud: per_dof(),
            theta_hat: v(),
            zeta: v(),
            n_zeta: v(),
            eta: v(),
            varsigma: v(),
        }
    }

    pub fn len(&self) -> usize {
        self.t.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Degrees of freedom of the plant the trace records.
    pub fn dofs(&self) -> usize {
        self.q.len()
    }

    /// Time of the last recorded sample.
    pub fn last_time(&self) -> Option<f64> {
        self.t.last().copied()
    }

    pub(crate) fn push<const N: usize>(&mut self, s: &Sample<N>) {
        self.t.push(s.t);
        for i in 0..N {
            self.q[i].push(s.q[i]);
            self.qd[i].push(s.qd[i]);
            self.e1[i].push(s.e1[i]);
            self.e2[i].push(s.e2[i]);
            self.chi[i].push(s.command.chi[i]);
            self.tau_c[i].push(s.command.tau_c[i]);
            self.tau[i].push(s.tau[i]);
            self.taud[i].push(s.taud[i]);
        }
        self.theta_hat.push(s.command.estimate);
        if let Some(n) = s.command.nussbaum {
            self.zeta.push(n.zeta);
            self.n_zeta.push(n.n_zeta);
            self.eta.push(n.eta);
            self.varsigma.push(n.varsigma);
        }
    }

    /// Every column with its CSV name, in CSV order. Columns a scheme does not have
    /// are empty.
    pub fn columns(&self) -> Vec<(String, &[f64])> {
        let mut out: Vec<(String, &[f64])> = vec![("t".into(), &self.t)];
        for (stem, get) in PER_DOF {
            for (i, column) in get(self).iter().enumerate() {
                out.push((format!("{stem}{}", i + 1), column));
            }
        }
        out.extend([
            ("theta_hat".into(), &self.theta_hat[..]),
            ("zeta".into(), &self.zeta[..]),
            ("n_zeta".into(), &self.n_zeta[..]),
            ("eta".into(), &self.eta[..]),
            ("varsigma".into(), &self.varsigma[..]),
        ]);
        out
    }

    /// Rebuilds a trace from named columns, as [`Trace::columns`] names them; the
    /// degrees of freedom are those with a `q` column (`q1`, `q2`, …), and the
    /// columns of a Nussbaum gain may be missing. Every column given must have the
    /// length of `t`.
    pub fn from_columns(mut column: impl FnMut(&str) -> Option<Vec<f64>>) -> Result<Trace, String> {
        let t = column("t").ok_or("the column t is missing")?;
        let n = t.len();
        let mut take = |name: &str, optional: bool| -> Result<Vec<f64>, String> {
            match column(name) {
                Some(v) if v.len() == n || (optional && v.is_empty()) => Ok(v),
                Some(v) => Err(format!(
                    "the column {name} has {} values where t has {n}",
                    v.len()
                )),
                None if optional => Ok(Vec::new()),
                None => Err(format!("the column {name} is missing")),
            }
        };
        let mut q = Vec::new();
        while let Ok(v) = take(&format!("q{}", q.len() + 1), false) {
            q.push(v);
        }
        if q.is_empty() {
            return Err("the column q1 is missing".into());
        }
        let dofs = q.len();
        let mut trace = Trace {
            t: Vec::new(),
            q,
            ..Trace::default()
        };
        for (stem, _) in &PER_DOF[1..] {
            let columns = (1..=dofs)
                .map(|i| take(&format!("{stem}{i}"), false))
                .collect::<Result<Vec<_>, _>>()?;
            match *stem {
                "qd" => trace.qd = columns,
                "e1_" => trace.e1 = columns,
                "e2_" => trace.e2 = columns,
                "chi" => trace.chi = columns,
                "tau_c" => trace.tau_c = columns,
                "tau" => trace.tau = columns,
                _ => trace.taud = columns,
            }
        }
        trace.theta_hat = take("theta_hat", false)?;
        trace.zeta = take("zeta", true)?;
        trace.n_zeta = take("n_zeta", true)?;
        trace.eta = take("eta", true)?;
        trace.varsigma = take("varsigma", true)?;
        trace.t = t;
        Ok(trace)
    }

    /// The trace as CSV with a header row; an empty column gives empty fields.
    /// Numbers are written in Rust's shortest round-trip form, so the text is the
    /// same bytes on every platform that computed the same bits.
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        let cols = self.columns();
        let mut out = String::with_capacity(self.len() * cols.len() * 12);
        let names: Vec<&str> = cols.iter().map(|c| c.0.as_str()).collect();
        out.push_str(&names.join(","));
        out.push('\n');
        for row in 0..self.len() {
            for (c, (_, values)) in cols.iter().enumerate() {
                if c > 0 {
                    out.push(',');
                }
                if let Some(v) = values.get(row) {
                    let _ = write!(out, "{v}");
                }
            }
            out.push('\n');
        }
        out
    }
}
