//! The outcome a map shows in each cell: whether the run reached the horizon, when
//! it ended, or one of the per-DOF metrics, by name as `--metric` reads it.

use crate::sim::{Run, Status};

/// The outcome a map shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// 1 when the run reached the horizon, else 0 (a cell: the share of its seeds).
    Status,
    /// The time the run ended, t_f when it ran to the end.
    StopTime,
    /// A per-DOF metric: one element, or all of them reduced as `PerDof::reduce`.
    PerDof(PerDof, Option<usize>),
}

/// The per-DOF metrics a map can show.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PerDof {
    Iae,
    Miac,
    MaxE1,
    Margin,
    Chattering,
}

impl PerDof {
    const ALL: [PerDof; 5] = [
        PerDof::Iae,
        PerDof::Miac,
        PerDof::MaxE1,
        PerDof::Margin,
        PerDof::Chattering,
    ];

    fn name(self) -> &'static str {
        match self {
            PerDof::Iae => "iae",
            PerDof::Miac => "miac",
            PerDof::MaxE1 => "max_e1",
            PerDof::Margin => "margin",
            PerDof::Chattering => "chattering",
        }
    }

    fn values(self, run: &Run) -> &[f64] {
        let m = &run.metrics;
        match self {
            PerDof::Iae => &m.iae,
            PerDof::Miac => &m.miac,
            PerDof::MaxE1 => &m.max_abs_e,
            PerDof::Margin => &m.margin,
            PerDof::Chattering => &m.chattering,
        }
    }

    /// All degrees of freedom in one number: the sum of the integrals (IAE, MIAC,
    /// chattering), the largest |e1|, the smallest margin.
    fn reduce(self, v: &[f64]) -> f64 {
        match self {
            PerDof::MaxE1 => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            PerDof::Margin => v.iter().copied().fold(f64::INFINITY, f64::min),
            _ => v.iter().sum(),
        }
    }
}

/// The outcomes a map's menu offers, with their words: each of them over every
/// degree of freedom (`Metric::parse` takes one DOF too).
pub const MENU: [(&str, &str); 7] = [
    ("status", "ran to the end or stopped"),
    ("stop_time", "time the run ended"),
    ("iae", "IAE (sum over the DOFs)"),
    ("miac", "MIAC (sum over the DOFs)"),
    ("max_e1", "largest |e1|"),
    ("margin", "smallest margin to κ_c"),
    ("chattering", "chattering (sum over the DOFs)"),
];

/// The metric names, for error messages and help.
pub const METRICS: &str = "status, stop_time, iae, miac, max_e1, margin, chattering (all DOFs: the sums of iae, miac and chattering, the largest max_e1, the smallest margin), or one DOF as iae1, miac2, max_e1_1, margin1, chattering2";

impl Metric {
    /// Reads a metric name for a plant with `dofs` degrees of freedom.
    pub fn parse(name: &str, dofs: usize) -> Result<Metric, String> {
        match name {
            "status" => return Ok(Metric::Status),
            "stop_time" => return Ok(Metric::StopTime),
            _ => {}
        }
        for m in PerDof::ALL {
            let Some(rest) = name.strip_prefix(m.name()) else {
                continue;
            };
            if rest.is_empty() {
                return Ok(Metric::PerDof(m, None));
            }
            let digits = if m == PerDof::MaxE1 {
                rest.strip_prefix('_')
            } else {
                Some(rest)
            };
            if let Some(i) = digits.and_then(|d| d.parse::<usize>().ok()) {
                if (1..=dofs).contains(&i) {
                    return Ok(Metric::PerDof(m, Some(i - 1)));
                }
                return Err(format!("{name}: the plant has degrees of freedom 1 to {dofs}"));
            }
        }
        Err(format!("unknown metric {name:?}; choose {METRICS}"))
    }

    /// The name as given to `--metric` and as the column of grid.csv.
    pub fn name(self) -> String {
        match self {
            Metric::Status => "status".into(),
            Metric::StopTime => "stop_time".into(),
            Metric::PerDof(PerDof::MaxE1, Some(i)) => format!("max_e1_{}", i + 1),
            Metric::PerDof(m, Some(i)) => format!("{}{}", m.name(), i + 1),
            Metric::PerDof(m, None) => m.name().into(),
        }
    }

    /// What a cell of a map over `seeds` seeds shows, in words.
    pub fn describe(self, seeds: u64) -> String {
        let what = match self {
            Metric::Status if seeds == 1 => return "ran to the end".into(),
            Metric::Status => return format!("share of {seeds} seeds that ran to the end"),
            Metric::StopTime => "t_end [s]".into(),
            Metric::PerDof(m, None) => format!(
                "{}, {} over the DOFs",
                m.name(),
                match m {
                    PerDof::MaxE1 => "largest",
                    PerDof::Margin => "smallest",
                    _ => "sum",
                }
            ),
            m => m.name(),
        };
        if seeds == 1 {
            what
        } else {
            format!("{what}, median of {seeds} seeds")
        }
    }

    /// The metric of one run.
    pub fn of(self, run: &Run) -> f64 {
        match self {
            Metric::Status => f64::from(u8::from(run.status == Status::Ok)),
            Metric::StopTime => run.t_end(),
            Metric::PerDof(m, Some(i)) => m.values(run)[i],
            Metric::PerDof(m, None) => m.reduce(m.values(run)),
        }
    }

    /// Whether grid.csv has a column of its own for it (status and stop_time are
    /// the `ran` and `t_end` columns).
    pub fn has_column(self) -> bool {
        matches!(self, Metric::PerDof(..))
    }
}
