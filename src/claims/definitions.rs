//! The claims C1-C8 of docs/reproduction.md, each quoted from the paper's Section
//! IV, with the checks that test them: the readings the study runs (the paper as
//! printed, kappa-c, gentle-start, the tight bound), each preset's own integrator
//! and step, noise seeds 1-20.

use super::{Check, Claim, Predicate, Reading};
use crate::scheme::Scheme::{self, Damwooc, Direct, Iamwooc, Indirect, Smc};

/// The seeds every check takes unless a plan sets another count: the study's 20.
pub const SEEDS: u64 = 20;
const LAWS: &[Scheme] = &[Direct, Indirect];
const WITH_SMC: &[Scheme] = &[Smc, Direct, Indirect];
const FIG_6: &[Scheme] = &[Direct, Indirect, Damwooc, Iamwooc];

/// Θ̂, θ̂ and ζ at or above this count as run away: the bounded runs of the
/// study stay below 5, the breakdowns reach 1e4 and more.
const RUN_AWAY: f64 = 100.0;

const PRINTED: &str = "The paper as printed. It prints no κ_d; κ_d = 1, the smallest value its Assumption 3 allows (|q_d| reaches 1), gives the widest error bound, κ = 0.22 rad, and puts joint 1's initial error at 91 % of it.";
const KAPPA_C: &str = "κ_d = 0 reads the error bound as the output bound (κ = κ_c = 1.22 rad). This leaves Assumption 3 (|q_d,i| ≤ κ_d,i), so the design guarantees only |e1,i| < κ_i, that is |q_i| < 2.22 rad: what the runs show of |q_i| < κ_c,i is an observation, not a guarantee.";
const GENTLE: &str = "A quarter of the printed initial error (q(0) = [0.05, 1.025]) with the printed bounds, inside Assumption 3. The paper's barrier argument (its Lemma 7) takes δ_i > 1 and the paper runs δ_i = 0.3, so its proof does not cover this run either.";
const LIMIT: &str = "A limit as t → ∞: a run that reaches its horizon can show the error settling into a band, never that it tends to 0; a run that stops before its horizon shows a loop that does not get there.";
const BOUNDED: &str = "Boundedness is asymptotic too: a finite run can show a signal staying below a level over its horizon, or running away past it (the level is 100).";
const SATURATED: &str = "The applied torque is bounded by construction: the actuator clips it at τ_m,i = 25 N·m (the hard saturation of the paper's eq. (2), which the presets run). \"Reasonable\" has no number in the paper; it is read as a command that stays inside the limit most of the time.";
const LONG: &str = "The kappa-c reading over 400 s, ten periods of q_d.";
const SAME: &str = "\"Basically the same\" IAE is read as within 10 %, several times the differences of the paper's own Table 1 (1.6 % and 0.3 %); \"the same\" MIAC as within 1 %, although the Table's MIAC differ by factors of 5.6 and 4.0.";
const SMC_READ: &str = "Under the preset's auto integrator SMC runs as its sliding solution (the continuous-time law's own motion) and the laws with ROS2, so the chattering indices compare continuous-time torques; sampled at 1 kHz SMC chatters (study section 6). \"Severe\" is read as at least 10 times the laws' index.";
const TIGHT: &str = "The study's tight-bound reading (docs/readings/tight-bound.json): κ_c = 1.03 with κ_d = 1, so κ = 0.03 rad, and e1(0) = 0.005 rad, a bound tight enough for the unconstrained laws' overshoot of |q_d| = 1 to cross it.";

const fn check(
    preset: &'static str,
    schemes: &'static [Scheme],
    t_f: Option<f64>,
    note: &'static str,
) -> Check {
    Check {
        preset,
        schemes,
        seeds: SEEDS,
        t_f,
        note,
    }
}

const TORQUE: Predicate = Predicate::TorqueModerate { most: 0.01 };
const ESTIMATE: Predicate = Predicate::EstimateBounded { bound: RUN_AWAY };
const NUSSBAUM: Predicate = Predicate::NussbaumBounded {
    zeta: RUN_AWAY,
    n_zeta: RUN_AWAY * RUN_AWAY,
};
const SAME_ACCURACY: Predicate = Predicate::SameAccuracy { iae: 0.1, miac: 0.01 };
const SMC_COMPARED: Predicate = Predicate::SmcFastCoarseChattering { chattering: 10.0 };

/// Every claim, in the study's order.
pub static CLAIMS: &[Claim] = &[
    Claim {
        id: "C1",
        statement: "the direct/indirect neuroadaptive control law can force the output q of RM to track q_d with satisfactory performance and the output q does not violate the constraint boundaries",
        short: "direct and indirect track q_d and keep |q| < κ_c",
        predicate: Predicate::Tracks,
        if_holds: Reading::Observed,
        checks: &[
            check("paper-printed", LAWS, None, PRINTED),
            check("kappa-c", LAWS, None, KAPPA_C),
            check("gentle-start", LAWS, None, GENTLE),
        ],
    },
    Claim {
        id: "C2",
        statement: "the designed control law can force the tracking error e1,i converges to zero as t → ∞, i.e., e1,i → 0 as t → ∞",
        short: "e1 → 0 as t → ∞",
        predicate: Predicate::Settles,
        if_holds: Reading::Observed,
        checks: &[
            check("kappa-c", LAWS, None, LIMIT),
            check("kappa-c", LAWS, Some(400.0), LONG),
            check("gentle-start", LAWS, None, LIMIT),
        ],
    },
    Claim {
        id: "C3",
        statement: "Fig. 3 shows the curve of control input τ , which are bounded and reasonable",
        short: "τ bounded and reasonable",
        predicate: TORQUE,
        if_holds: Reading::Guaranteed,
        checks: &[
            check("paper-printed", LAWS, None, SATURATED),
            check("kappa-c", LAWS, None, SATURATED),
            check("gentle-start", LAWS, None, SATURATED),
        ],
    },
    Claim {
        id: "C4",
        statement: "The estimation values Θ̂ and θ̂ are drawn in Fig. 4, which implied that Θ̂ and θ̂ are bounded",
        short: "Θ̂ and θ̂ bounded",
        predicate: ESTIMATE,
        if_holds: Reading::Observed,
        checks: &[
            check("kappa-c", LAWS, None, BOUNDED),
            check("kappa-c", LAWS, Some(400.0), LONG),
            check("gentle-start", LAWS, None, BOUNDED),
        ],
    },
    Claim {
        id: "C5",
        statement: "Fig. 5 shows that the Nussbaum function N(ζ) and its variable ζ are bounded",
        short: "ζ and N(ζ) bounded",
        predicate: NUSSBAUM,
        if_holds: Reading::Observed,
        checks: &[
            check("kappa-c", LAWS, None, BOUNDED),
            check("kappa-c", LAWS, Some(400.0), LONG),
            check("gentle-start", LAWS, None, BOUNDED),
        ],
    },
    Claim {
        id: "C6",
        statement: "From the index of IAE, the control accuracy of the direct and indirect neuroadaptive control law is basically the same, which indicates that the number of NN do not affected the control accuracy. In addition, the index of MIAC under the two control laws is also the same.",
        short: "direct and indirect: the same IAE and MIAC",
        predicate: SAME_ACCURACY,
        if_holds: Reading::Observed,
        checks: &[
            check("kappa-c", LAWS, None, SAME),
            check("gentle-start", LAWS, None, SAME),
        ],
    },
    Claim {
        id: "C7",
        statement: "the SMC law exhibits the fast response performance, but the tracking control accuracy is poorer than that of our proposed control schemes. In addition, it can be clearly seen form Fig. 3 that there exists severe chattering in the curve of control input τ",
        short: "SMC: faster, less accurate, chatters",
        predicate: SMC_COMPARED,
        if_holds: Reading::Observed,
        checks: &[
            check("kappa-c", WITH_SMC, None, SMC_READ),
            check("gentle-start", WITH_SMC, None, SMC_READ),
        ],
    },
    Claim {
        id: "C8",
        statement: "the output q_i (i = 1, 2) under DAMWOOC/IAMWOOC violates the constraint boundary, which show that the output constraint capability of the proposed control schemes is verified",
        short: "DAMWOOC and IAMWOOC break the constraint, the laws keep it",
        predicate: Predicate::UnconstrainedBreaks,
        if_holds: Reading::Observed,
        checks: &[
            check("kappa-c", FIG_6, None, KAPPA_C),
            check("tight-bound", FIG_6, None, TIGHT),
        ],
    },
];
