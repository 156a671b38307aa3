//! Rate studies: each scheme run as a sampled-data controller (`digital`) over a
//! range of sampling rates, beside its continuous-time run: per rate its status,
//! IAE, MIAC and chattering, and per scheme the slowest rate at which it still runs
//! the whole horizon and the slowest at which its IAE is within 1 % of continuous
//! time. The members are plain scenarios, so any caller can map them over cores.

use std::fmt::Write;

use serde::{Deserialize, Serialize};

use crate::scenario::Scenario;
use crate::scheme::Scheme;
use crate::sim::{Run, Status};
use crate::text::num;

/// The rates in Hz a rate study spans unless told otherwise: `els rates`'
/// default, 100 Hz to 100 kHz.
pub const RANGE: (f64, f64) = (100.0, 100_000.0);

/// The rates in Hz the page's rate study spans, 100 Hz to 20 kHz: every rate runs
/// in the page's workers, and the 50 and 100 kHz runs alone would take longer
/// than all the others together (their plant steps are as fine as dt).
pub const PAGE_RANGE: (f64, f64) = (100.0, 20_000.0);

/// The sampling rates in Hz of the 1-2-5 series from `from` to `to` whose
/// sampling periods `base` can take (a whole multiple of its dt, or dividing it).
pub fn rates(base: &Scenario, from: f64, to: f64) -> Vec<f64> {
    let mut out = Vec::new();
    let mut decade = 10f64.powf(from.log10().floor());
    while decade <= to {
        for m in [1.0, 2.0, 5.0] {
            let rate = m * decade;
            if rate >= from * (1.0 - 1e-9)
                && rate <= to * (1.0 + 1e-9)
                && member(base, rate).validate().is_ok()
            {
                out.push(rate);
            }
        }
        decade *= 10.0;
    }
    out
}

/// The lines of `scheme` in continuous time and at each of `rates`, in that order,
/// one run after another (the CLI maps the members over cores instead).
pub fn study(base: &Scenario, scheme: Scheme, rates: &[f64]) -> Result<Vec<RateLine>, crate::ScenarioError> {
    let mut continuous = base.clone();
    continuous.digital = Default::default();
    let mut lines = vec![RateLine::of(&crate::simulate(&continuous, scheme)?, 0.0)];
    for &rate in rates {
        lines.push(RateLine::of(&crate::simulate(&member(base, rate), scheme)?, rate));
    }
    Ok(lines)
}

/// `base` sampled at `rate` Hz; its other digital fields are kept.
pub fn member(base: &Scenario, rate: f64) -> Scenario {
    let mut s = base.clone();
    s.digital.ts = 1.0 / rate;
    s
}

/// What a rate study keeps of one run: its rate (0 for continuous time).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RateLine {
    pub scheme: Scheme,
    pub rate: f64,
    pub status: Status,
    pub t_end: f64,
    pub iae: Vec<f64>,
    pub miac: Vec<f64>,
    pub chattering: Vec<f64>,
}

impl RateLine {
    pub fn of(run: &Run, rate: f64) -> Self {
        Self {
            scheme: run.scheme,
            rate,
            status: run.status,
            t_end: run.t_end(),
            iae: run.metrics.iae.clone(),
            miac: run.metrics.miac.clone(),
            chattering: run.metrics.chattering.clone(),
        }
    }

    /// Whether its IAE is within `share` of `reference`'s for every degree of freedom.
    fn iae_within(&self, reference: &RateLine, share: f64) -> bool {
        self.status == Status::Ok
            && self
                .iae
                .iter()
                .zip(&reference.iae)
                .all(|(a, b)| (a - b).abs() <= share * b.abs())
    }
}

/// rates.csv: one line per run, the continuous-time run of each scheme first
/// (rate 0), with the IAE relative to it.
pub fn rates_csv(lines: &[RateLine]) -> String {
    let dofs = lines.first().map_or(0, |l| l.iae.len());
    let mut out = String::from("scheme,rate_hz,ts,status,t_end");
    for name in ["iae", "iae_rel", "miac", "chattering"] {
        for i in 1..=dofs {
            let _ = write!(out, ",{name}{i}");
        }
    }
    out.push('\n');
    for l in lines {
        let reference = lines.iter().find(|c| c.scheme == l.scheme && c.rate == 0.0);
        let ts = if l.rate > 0.0 { 1.0 / l.rate } else { 0.0 };
        let _ = write!(
            out,
            "{},{},{},{},{}",
            l.scheme.name(),
            l.rate,
            ts,
            l.status.name(),
            l.t_end
        );
        let rel: Vec<f64> = match reference {
            Some(r) => l.iae.iter().zip(&r.iae).map(|(a, b)| a / b - 1.0).collect(),
            None => vec![f64::NAN; dofs],
        };
        for v in l.iae.iter().chain(&rel).chain(&l.miac).chain(&l.chattering) {
            let _ = write!(out, ",{v}");
        }
        out.push('\n');
    }
    out
}

/// Per scheme, the slowest rate that runs the whole horizon and the slowest whose
/// IAE is within 1 % of continuous time (a rate only counts when every faster one
/// in the study does too), with the continuous-time IAE and chattering beside.
pub fn summary(lines: &[RateLine]) -> String {
    let mut out = String::new();
    let mut schemes: Vec<Scheme> = lines.iter().map(|l| l.scheme).collect();
    schemes.dedup();
    for scheme in schemes {
        let Some(reference) = lines.iter().find(|l| l.scheme == scheme && l.rate == 0.0) else {
            continue;
        };
        let mut sampled: Vec<&RateLine> = lines
            .iter()
            .filter(|l| l.scheme == scheme && l.rate > 0.0)
            .collect();
        sampled.sort_by(|a, b| b.rate.total_cmp(&a.rate)); // fastest first
        let slowest = |ok: &dyn Fn(&RateLine) -> bool| {
            sampled
                .iter()
                .take_while(|l| ok(l))
                .last()
                .map_or_else(|| "none in the study".to_string(), |l| format!("{} Hz", l.rate))
        };
        let list = |v: &[f64]| v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(", ");
        let _ = writeln!(
            out,
            "{}: runs the horizon down to {}; IAE within 1 % of continuous time down to {} (continuous time: IAE {}, chattering {})",
            scheme.name(),
            slowest(&|l| l.status == Status::Ok),
            slowest(&|l| l.iae_within(reference, 0.01)),
            list(&reference.iae),
            list(&reference.chattering),
        );
    }
    out
}
