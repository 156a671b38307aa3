//! The signals a chart, a "what to look for" line or an ensemble band reads from
//! a trace, and one scheme's trace as they read it (the current run's or a pin's).

use super::{Run, Trace};
use crate::scheme::Scheme;

/// One scheme's trace, as the charts read it: the current run, or a pinned one
/// (drawn dashed, under the pin's label).
#[derive(Clone, Copy, Debug)]
pub struct Curves<'a> {
    pub scheme: Scheme,
    pub trace: &'a Trace,
    pub pin: Option<&'a str>,
}

impl<'a> Curves<'a> {
    /// The curves of every run.
    pub fn of(runs: &'a [Run]) -> Vec<Curves<'a>> {
        runs.iter()
            .map(|r| Curves {
                scheme: r.scheme,
                trace: &r.trace,
                pin: None,
            })
            .collect()
    }
}

/// A signal one panel shows, for every scheme given. Joints count from 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    /// q_i against q_d,i with ±κ_c,i.
    Tracking(usize),
    /// e1,i with ±κ_i.
    Error(usize),
    /// Applied τ_i with ±τ_m,i.
    Torque(usize),
    /// Θ̂ / θ̂ of the neuroadaptive schemes.
    Estimate,
    /// ζ.
    Zeta,
    /// N(ζ).
    NZeta,
}

impl Signal {
    /// Every signal of a plant with `dofs` degrees of freedom, in the page's order:
    /// tracking, error and torque per degree of freedom, then the adaptive signals.
    pub fn all(dofs: usize) -> Vec<Signal> {
        let per_dof = [Signal::Tracking, Signal::Error, Signal::Torque];
        per_dof
            .iter()
            .flat_map(|make| (0..dofs).map(make))
            .chain([Signal::Estimate, Signal::Zeta, Signal::NZeta])
            .collect()
    }

    /// The name used by the page and in URLs (`tracking1`, `error2`, `theta`, …).
    pub fn name(self) -> String {
        match self {
            Signal::Tracking(i) => format!("tracking{}", i + 1),
            Signal::Error(i) => format!("error{}", i + 1),
            Signal::Torque(i) => format!("torque{}", i + 1),
            Signal::Estimate => "theta".into(),
            Signal::Zeta => "zeta".into(),
            Signal::NZeta => "nzeta".into(),
        }
    }

    /// The band signal an ensemble keeps of this signal (`q1`, `e1_2`, `tau1`), if
    /// it keeps one.
    pub fn band_name(self) -> Option<String> {
        match self {
            Signal::Tracking(i) => Some(format!("q{}", i + 1)),
            Signal::Error(i) => Some(format!("e1_{}", i + 1)),
            Signal::Torque(i) => Some(format!("tau{}", i + 1)),
            _ => None,
        }
    }

    /// The signal called `name` for a plant with `dofs` degrees of freedom.
    pub fn from_name(name: &str, dofs: usize) -> Option<Signal> {
        Signal::all(dofs).into_iter().find(|s| s.name() == name)
    }
}
