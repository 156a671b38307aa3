//! The five schemes the playground compares, as values: each builds its controller
//! from a scenario, and the simulator never asks which one it runs.

use serde::{Deserialize, Serialize};

use crate::control::neuroadaptive::{ErrorShaping, LearningGains, Neuroadaptive};
use crate::control::rbf::Rbf;
use crate::control::smc::Smc;
use crate::control::Controller;
use crate::model::{two_link, Vector};
use crate::scenario::{Scenario, ScenarioError};

/// One of the compared schemes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// Direct neuroadaptive law (30)-(33).
    Direct,
    /// Indirect neuroadaptive law (41)-(44).
    Indirect,
    /// Direct law without the output constraint (paper Fig. 6).
    Damwooc,
    /// Indirect law without the output constraint (paper Fig. 6).
    Iamwooc,
    /// Terminal sliding-mode baseline, eqs. (52)-(54).
    Smc,
}

/// A row of the paper's Table 1, about the two-link arm: IAE of e1,i and MIAC of τ_i
/// as reported.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PaperMetrics {
    pub iae: [f64; two_link::DOF],
    pub miac: [f64; two_link::DOF],
}

impl Scheme {
    /// Every scheme, in the order tables and legends list them.
    pub const ALL: [Scheme; 5] = [
        Scheme::Direct,
        Scheme::Indirect,
        Scheme::Smc,
        Scheme::Damwooc,
        Scheme::Iamwooc,
    ];

    /// The name used in files, URLs and the CLI.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Direct => "direct",
            Scheme::Indirect => "indirect",
            Scheme::Damwooc => "damwooc",
            Scheme::Iamwooc => "iamwooc",
            Scheme::Smc => "smc",
        }
    }

    /// What the scheme is, in two sentences for a student: the law, the paper's
    /// equations, and what sets it apart.
    pub fn description(self) -> &'static str {
        match self {
            Scheme::Direct => "The paper's direct neuroadaptive law, eqs. (30)-(33): one RBF network per joint and one learned virtual parameter Θ̂, with the torque τ_c = N(ζ) η χ scaled by a Nussbaum gain N(ζ). Its barrier term ψ(e1) keeps each tracking error |e1,i| below its bound κ_i (the output constraint).",
            Scheme::Indirect => "The paper's indirect neuroadaptive law, eqs. (41)-(44): the same structure as the direct law with a single RBF network and its estimate θ̂, so fewer terms to compute, under the same output constraint.",
            Scheme::Smc => "The comparison law after the paper's reference [20], eqs. (52)-(54): a terminal sliding surface S = e2 + λ sig(e1)^γ, an RBF compensator with weights Ŵ and a switching term b_δ S/‖S‖. It has no Nussbaum gain and no output constraint, and its torque switches rapidly (chattering).",
            Scheme::Damwooc => "The direct law without output constraint (paper Fig. 6): χ = e2 + δ e1 replaces the barrier term, so nothing keeps |e1,i| below κ_i. It needs no bound on the initial error, and its output may leave |q_i| < κ_c,i.",
            Scheme::Iamwooc => "The indirect law without output constraint (paper Fig. 6): χ = e2 + δ e1 replaces the barrier term, so nothing keeps |e1,i| below κ_i. It needs no bound on the initial error, and its output may leave |q_i| < κ_c,i.",
        }
    }

    /// A label for legends.
    pub fn label(self) -> &'static str {
        match self {
            Scheme::Direct => "Direct (30)",
            Scheme::Indirect => "Indirect (41)",
            Scheme::Damwooc => "DAMWOOC",
            Scheme::Iamwooc => "IAMWOOC",
            Scheme::Smc => "SMC [20]",
        }
    }

    /// The scheme called `name`.
    pub fn from_name(name: &str) -> Option<Scheme> {
        Scheme::ALL.into_iter().find(|s| s.name() == name)
    }

    /// Every scheme's name, for messages: "direct, indirect, smc, damwooc, iamwooc".
    pub fn names() -> String {
        Scheme::ALL.map(Scheme::name).join(", ")
    }

    /// The schemes the page runs when it opens: the paper's two laws and its
    /// baseline (the unconstrained variants are one toggle away).
    pub const SHOWN_AT_FIRST: [Scheme; 3] = [Scheme::Direct, Scheme::Indirect, Scheme::Smc];

    /// Whether the scheme is designed to keep |e1,i| < κ_i.
    pub fn constrained(self) -> bool {
        matches!(self, Scheme::Direct | Scheme::Indirect)
    }

    /// Whether the control law is discontinuous in the state (the sliding-mode
    /// law's robust term b_δ S/‖S‖ jumps at S = 0), which error-controlled
    /// integrators handle badly.
    pub fn discontinuous(self) -> bool {
        self == Scheme::Smc
    }

    /// The scenario's top-level groups a run of this scheme reads: a change
    /// anywhere else leaves its run exactly as it was, so the page reuses it.
    pub fn inputs(self) -> Vec<&'static str> {
        const SHARED: [&str; 7] = [
            "plant",
            "actuator",
            "disturbance",
            "task",
            "network",
            "sim",
            "digital",
        ];
        let own: &[&str] = match self {
            Scheme::Direct | Scheme::Damwooc => &["nussbaum", "direct"],
            Scheme::Indirect | Scheme::Iamwooc => &["nussbaum", "indirect"],
            Scheme::Smc => &["smc"],
        };
        SHARED.iter().chain(own).copied().collect()
    }

    /// Whether the scheme has a Nussbaum gain (ζ, N(ζ)).
    pub fn has_nussbaum(self) -> bool {
        self != Scheme::Smc
    }

    /// What the paper's Table 1 reports for the scheme, if anything.
    pub fn paper_metrics(self) -> Option<PaperMetrics> {
        match self {
            Scheme::Direct => Some(PaperMetrics {
                iae: [0.782, 0.2697],
                miac: [6.54, 6.552],
            }),
            Scheme::Indirect => Some(PaperMetrics {
                iae: [0.7948, 0.2704],
                miac: [1.163, 1.634],
            }),
            _ => None,
        }
    }

    /// The scheme's controller for a plant of `N` degrees of freedom under
    /// `scenario`, after checking the scheme's own precondition (Assumption 3 for a
    /// constrained scheme).
    pub fn controller<const N: usize>(
        self,
        scenario: &Scenario,
    ) -> Result<Box<dyn Controller<N>>, ScenarioError> {
        if self.constrained() {
            scenario.validate_initial_error(self.name())?;
        }
        let rbf = Rbf::new(&scenario.network, 2 * N);
        let task = &scenario.task;
        let delta = Vector::<N>::from_column_slice(&task.delta);
        let kappa = Vector::<N>::from_column_slice(&task.kappa());
        let neuro = |gains: LearningGains, networks: usize, constrained: bool| -> Box<dyn Controller<N>> {
            Box::new(Neuroadaptive::new(
                gains,
                if constrained {
                    ErrorShaping::Constrained { delta, kappa }
                } else {
                    ErrorShaping::Unconstrained { delta }
                },
                networks,
                rbf.clone(),
                scenario.nussbaum.function,
                scenario.nussbaum.zeta0,
            ))
        };
        Ok(match self {
            Scheme::Direct => neuro((&scenario.direct).into(), N, true),
            Scheme::Indirect => neuro((&scenario.indirect).into(), 1, true),
            Scheme::Damwooc => neuro((&scenario.direct).into(), N, false),
            Scheme::Iamwooc => neuro((&scenario.indirect).into(), 1, false),
            Scheme::Smc => Box::new(Smc::<N>::new(scenario.smc.clone(), rbf)),
        })
    }
}

impl std::fmt::Display for Scheme {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
