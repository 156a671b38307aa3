//! The metrics a lesson may read off a run, by their names in metrics.json: what
//! each is in words, its unit on a plant, whether it has a value per degree of
//! freedom, which schemes have it, and its value in a run's outcome.

use serde::Serialize;

use super::Outcome;
use crate::catalog::Dof;
use crate::scheme::Scheme;
use crate::sim::metrics::SETTLING_BAND;

/// The unit of a metric, resolved for a plant's degree of freedom.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Unit {
    Seconds,
    /// The coordinate's unit times s (an IAE).
    CoordinateSeconds,
    Coordinate,
    Effort,
    /// The generalised force's unit per s (a chattering index).
    EffortPerSecond,
    /// A ratio or an estimate.
    None,
}

/// One metric of metrics.json.
#[derive(Debug, Serialize)]
pub struct MetricDef {
    /// Its key in metrics.json (`stop_t`, `iae`).
    pub name: &'static str,
    /// In words, for a sentence ("the IAE (integrated absolute error)").
    pub words: &'static str,
    /// Whether it has one value per degree of freedom.
    pub per_dof: bool,
    #[serde(skip)]
    unit: Unit,
    #[serde(skip)]
    has: fn(Scheme) -> bool,
    #[serde(skip)]
    read: fn(&Outcome, usize) -> Option<f64>,
}

fn every(_: Scheme) -> bool {
    true
}
fn not_smc(s: Scheme) -> bool {
    s != Scheme::Smc
}
fn smc(s: Scheme) -> bool {
    s == Scheme::Smc
}
fn nussbaum(s: Scheme) -> bool {
    s.has_nussbaum()
}

/// Every metric a lesson may name, in metrics.json's order.
pub const METRICS: [MetricDef; 16] = [
    MetricDef {
        name: "t_end",
        words: "end time",
        per_dof: false,
        unit: Unit::Seconds,
        has: every,
        read: |o, _| Some(o.t_end),
    },
    MetricDef {
        name: "stop_t",
        words: "stop time",
        per_dof: false,
        unit: Unit::Seconds,
        has: every,
        read: |o, _| o.status.stop_time(),
    },
    MetricDef {
        name: "iae",
        words: "IAE (integrated absolute error)",
        per_dof: true,
        unit: Unit::CoordinateSeconds,
        has: every,
        read: |o, i| o.metrics.iae.get(i).copied(),
    },
    MetricDef {
        name: "miac",
        words: "MIAC (mean absolute torque)",
        per_dof: true,
        unit: Unit::Effort,
        has: every,
        read: |o, i| o.metrics.miac.get(i).copied(),
    },
    MetricDef {
        name: "max_abs_e",
        words: "largest |e1|",
        per_dof: true,
        unit: Unit::Coordinate,
        has: every,
        read: |o, i| o.metrics.max_abs_e.get(i).copied(),
    },
    MetricDef {
        name: "max_abs_q",
        words: "largest |q|",
        per_dof: true,
        unit: Unit::Coordinate,
        has: every,
        read: |o, i| o.metrics.max_abs_q.get(i).copied(),
    },
    MetricDef {
        name: "margin",
        words: "margin κ_c − max |q|",
        per_dof: true,
        unit: Unit::Coordinate,
        has: every,
        read: |o, i| o.metrics.margin.get(i).copied(),
    },
    MetricDef {
        name: "settling_time",
        words: "settling time",
        per_dof: true,
        unit: Unit::Seconds,
        has: every,
        read: |o, i| o.metrics.settling_time.get(i).copied().flatten(),
    },
    MetricDef {
        name: "chattering",
        words: "chattering index",
        per_dof: true,
        unit: Unit::EffortPerSecond,
        has: every,
        read: |o, i| o.metrics.chattering.get(i).copied(),
    },
    MetricDef {
        name: "saturation_fraction",
        words: "share of the time its torque command is saturated",
        per_dof: true,
        unit: Unit::None,
        has: every,
        read: |o, i| o.metrics.saturation_fraction.get(i).copied(),
    },
    MetricDef {
        name: "theta_hat_final",
        words: "final Θ̂",
        per_dof: false,
        unit: Unit::None,
        has: not_smc,
        read: |o, _| o.metrics.theta_hat_final,
    },
    MetricDef {
        name: "theta_hat_peak",
        words: "largest Θ̂",
        per_dof: false,
        unit: Unit::None,
        has: not_smc,
        read: |o, _| o.metrics.theta_hat_peak,
    },
    MetricDef {
        name: "weight_norm_final",
        words: "final ‖Ŵ‖",
        per_dof: false,
        unit: Unit::None,
        has: smc,
        read: |o, _| o.metrics.weight_norm_final,
    },
    MetricDef {
        name: "weight_norm_peak",
        words: "largest ‖Ŵ‖",
        per_dof: false,
        unit: Unit::None,
        has: smc,
        read: |o, _| o.metrics.weight_norm_peak,
    },
    MetricDef {
        name: "zeta_final",
        words: "final ζ",
        per_dof: false,
        unit: Unit::None,
        has: nussbaum,
        read: |o, _| o.metrics.zeta_final,
    },
    MetricDef {
        name: "n_zeta_peak",
        words: "largest |N(ζ)|",
        per_dof: false,
        unit: Unit::None,
        has: nussbaum,
        read: |o, _| o.metrics.n_zeta_peak,
    },
];

impl MetricDef {
    /// The metric called `name`.
    pub fn named(name: &str) -> Option<&'static MetricDef> {
        METRICS.iter().find(|m| m.name == name)
    }

    /// Every metric's name, for messages.
    pub fn names() -> String {
        METRICS.map(|m| m.name).join(", ")
    }

    /// Whether runs of `scheme` have it.
    pub fn of(&self, scheme: Scheme) -> bool {
        (self.has)(scheme)
    }

    /// Its value in `outcome`, of the degree of freedom `joint` (from 1) when it has
    /// one per degree of freedom; None when the run has none (a stop time of a run
    /// that ran the horizon, a settling time of one that never settled).
    pub fn value(&self, outcome: &Outcome, joint: Option<usize>) -> Option<f64> {
        (self.read)(outcome, joint.map_or(0, |j| j - 1))
    }

    /// Its unit for the degree of freedom `joint` (from 1) of a plant whose degrees
    /// of freedom are `dofs`.
    pub fn unit(&self, dofs: &[Dof], joint: Option<usize>) -> String {
        let dof = dofs.get(joint.map_or(0, |j| j - 1));
        let coordinate = dof.map_or("", |d| d.unit);
        let effort = dof.map_or("", |d| d.effort_unit);
        match self.unit {
            Unit::Seconds => "s".into(),
            Unit::CoordinateSeconds => format!("{coordinate}·s"),
            Unit::Coordinate => coordinate.into(),
            Unit::Effort => effort.into(),
            Unit::EffortPerSecond => format!("{effort}/s"),
            Unit::None => String::new(),
        }
    }

    /// Why a run has no value, in words: "it did not stop, so it has no stop time".
    pub fn missing(&self) -> String {
        match self.name {
            "stop_t" => "it did not stop, so it has no stop time".into(),
            "settling_time" => format!("it never settled (|e1| below {SETTLING_BAND} from some time on)"),
            _ => format!("its run has no {}", self.words),
        }
    }
}
