//! Named trajectories on the output grid, struct of arrays: the one result type
//! that charts, CSV export and the JS boundary all read.

use serde::Serialize;

use super::Sample;

/// Signals of one run on the output grid (plus the last state reached).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Trace {
    pub t: Vec<f64>,
    pub q: [Vec<f64>; 2],
    pub qd: [Vec<f64>; 2],
    pub e1: [Vec<f64>; 2],
    pub e2: [Vec<f64>; 2],
    pub chi: [Vec<f64>; 2],
    pub tau_c: [Vec<f64>; 2],
    pub tau: [Vec<f64>; 2],
    pub taud: [Vec<f64>; 2],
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

impl Trace {
    /// An empty trace with room for `points` samples.
    pub fn with_capacity(points: usize) -> Self {
        let v = || Vec::with_capacity(points);
        let pair = || [v(), v()];
        Self {
            t: v(),
            q: pair(),
            qd: pair(),
            e1: pair(),
            e2: pair(),
            chi: pair(),
            tau_c: pair(),
            tau: pair(),
            taud: pair(),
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

    /// Time of the last recorded sample.
    pub fn last_time(&self) -> Option<f64> {
        self.t.last().copied()
    }

    pub(crate) fn push(&mut self, s: &Sample) {
        self.t.push(s.t);
        for i in 0..2 {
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
    pub fn columns(&self) -> Vec<(&'static str, &[f64])> {
        vec![
            ("t", &self.t),
            ("q1", &self.q[0]),
            ("q2", &self.q[1]),
            ("qd1", &self.qd[0]),
            ("qd2", &self.qd[1]),
            ("e1_1", &self.e1[0]),
            ("e1_2", &self.e1[1]),
            ("e2_1", &self.e2[0]),
            ("e2_2", &self.e2[1]),
            ("chi1", &self.chi[0]),
            ("chi2", &self.chi[1]),
            ("tau_c1", &self.tau_c[0]),
            ("tau_c2", &self.tau_c[1]),
            ("tau1", &self.tau[0]),
            ("tau2", &self.tau[1]),
            ("taud1", &self.taud[0]),
            ("taud2", &self.taud[1]),
            ("theta_hat", &self.theta_hat),
            ("zeta", &self.zeta),
            ("n_zeta", &self.n_zeta),
            ("eta", &self.eta),
            ("varsigma", &self.varsigma),
        ]
    }

    /// Rebuilds a trace from named columns, as [`Trace::columns`] names them; the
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
        let mut pair =
            |a: &str, b: &str| -> Result<[Vec<f64>; 2], String> { Ok([take(a, false)?, take(b, false)?]) };
        Ok(Trace {
            q: pair("q1", "q2")?,
            qd: pair("qd1", "qd2")?,
            e1: pair("e1_1", "e1_2")?,
            e2: pair("e2_1", "e2_2")?,
            chi: pair("chi1", "chi2")?,
            tau_c: pair("tau_c1", "tau_c2")?,
            tau: pair("tau1", "tau2")?,
            taud: pair("taud1", "taud2")?,
            theta_hat: take("theta_hat", false)?,
            zeta: take("zeta", true)?,
            n_zeta: take("n_zeta", true)?,
            eta: take("eta", true)?,
            varsigma: take("varsigma", true)?,
            t,
        })
    }

    /// The trace as CSV with a header row; an empty column gives empty fields.
    /// Numbers are written in Rust's shortest round-trip form, so the text is the
    /// same bytes on every platform that computed the same bits.
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        let cols = self.columns();
        let mut out = String::with_capacity(self.len() * cols.len() * 12);
        let names: Vec<&str> = cols.iter().map(|c| c.0).collect();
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
