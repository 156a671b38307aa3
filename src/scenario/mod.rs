//! The configuration of a run: one serde type holding every parameter of the model
//! spec, whose defaults are the paper's Section IV as printed (the `paper-printed`
//! preset). The same JSON shape is read by the CLI, the WASM bindings and the page;
//! any field left out keeps its default. [`Scenario::from_json`] and
//! [`Scenario::validate`] turn bad input into a [`ScenarioError`] naming the field.

use serde::{Deserialize, Serialize};
use thiserror::Error;

pub mod digital;
mod plants;
pub mod presets;
mod validate;

use crate::control::neuroadaptive::{DirectGains, IndirectGains};
use crate::control::nussbaum::NussbaumParams;
use crate::control::rbf::RbfParams;
use crate::control::smc::SmcGains;
use crate::model::actuator::Actuator;
use crate::model::disturbance::DisturbanceParams;
use crate::model::nlink::{self, NLinkArm};
use crate::model::vessel::Vessel;
use crate::model::{vessel, TwoLinkArm};
use digital::DigitalParams;
pub use plants::{PlantModel, PlantView};

/// Most integrator steps one run may take.
pub const MAX_STEPS: f64 = 1e7;
/// Most points one trace may hold.
pub const MAX_OUTPUT_POINTS: f64 = 1e6;
/// Longest title and description, in characters.
pub const MAX_TEXT: usize = 2000;

/// Task and output constraint (model spec §2) and the design constant δ, one entry
/// per degree of freedom.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Task {
    /// Initial joint angles q(0) in rad ([0.2, 1.1]).
    pub q0: Vec<f64>,
    /// Initial joint rates q̇(0) in rad/s ([0, 0]).
    pub dq0: Vec<f64>,
    /// Output bound κ_c: |q_i| < κ_c,i, in rad ([1.22, 1.22]).
    pub kappa_c: Vec<f64>,
    /// Bound κ_d on |q_d,i| in rad ([1, 1]); the error bound is κ = κ_c - κ_d, eq. (21).
    pub kappa_d: Vec<f64>,
    /// Design constants δ_i of eq. (20) ([0.3, 0.3]).
    pub delta: Vec<f64>,
}

impl Default for Task {
    fn default() -> Self {
        Self {
            q0: vec![0.2, 1.1],
            dq0: vec![0.0, 0.0],
            kappa_c: vec![1.22, 1.22],
            kappa_d: vec![1.0, 1.0],
            delta: vec![0.3, 0.3],
        }
    }
}

impl Task {
    /// The error bound κ_i = κ_c,i - κ_d,i, eq. (21).
    pub fn kappa(&self) -> Vec<f64> {
        self.kappa_c
            .iter()
            .zip(&self.kappa_d)
            .map(|(c, d)| c - d)
            .collect()
    }
}

/// The integration method.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Classic fourth-order Runge-Kutta at the fixed step dt.
    #[default]
    Rk4,
    /// Forward Euler at the fixed step dt.
    Euler,
    /// The L-stable Rosenbrock W-method ROS2 with error control: steps of at most
    /// dt, landing on every multiple of dt, within `rtol` and `atol`.
    Ros2,
    /// Each scheme's fastest converged method: ROS2 for the smooth neuroadaptive
    /// laws, the sliding solution for the discontinuous sliding-mode law.
    Auto,
    /// What `Auto` runs the sliding-mode law with: its sliding solution, the
    /// non-smooth terms solved implicitly in each stage of an IMEX Runge-Kutta
    /// scheme at the fixed step dt. A run's statistics name it; a scenario asks for
    /// it through `Auto`.
    Sliding,
}

impl Integrator {
    /// The names the field takes, in the order of the variants (as serde writes
    /// them); `sliding` is a run's resolved method, not a choice.
    pub const NAMES: &'static [&'static str] = &["rk4", "euler", "ros2", "auto"];

    /// The method that runs a scheme: `Auto` resolved by whether its law is smooth.
    pub fn for_law(self, discontinuous: bool) -> Integrator {
        match self {
            Integrator::Auto if discontinuous => Integrator::Sliding,
            Integrator::Auto => Integrator::Ros2,
            chosen => chosen,
        }
    }
}

/// Horizon, step and output grid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimParams {
    /// The integration method (`rk4`).
    pub integrator: Integrator,
    /// Integrator step in s (1e-4).
    pub dt: f64,
    /// Horizon t_f in s (40, one period of q_d).
    pub t_f: f64,
    /// Output grid step in s, a multiple of dt (0.01).
    pub out_dt: f64,
    /// Relative tolerance of an adaptive integrator (1e-5).
    pub rtol: f64,
    /// Absolute tolerance of an adaptive integrator (1e-7).
    pub atol: f64,
}

impl Default for SimParams {
    fn default() -> Self {
        Self {
            integrator: Integrator::Rk4,
            dt: 1e-4,
            t_f: 40.0,
            out_dt: 0.01,
            rtol: 1e-5,
            atol: 1e-7,
        }
    }
}

impl SimParams {
    /// Number of integrator steps from 0 to t_f.
    pub fn steps(&self) -> u64 {
        (self.t_f / self.dt).round() as u64
    }

    /// Integrator steps between two output points.
    pub fn output_every(&self) -> u64 {
        ((self.out_dt / self.dt).round() as u64).max(1)
    }
}

impl Task {
    /// Every field of the group, with its label, unit and range.
    pub const FIELDS: &'static [FieldSpec] = &[
        num(
            "task.q0",
            TASK,
            "q(0)",
            "q(0), initial position",
            COORDINATE,
            Ge(-3.2),
            Ge(3.2),
            true,
        ),
        num(
            "task.dq0",
            TASK,
            "q̇(0)",
            "q̇(0), initial rate",
            RATE,
            Ge(-100.0),
            Ge(100.0),
            true,
        ),
        num(
            "task.kappa_c",
            TASK,
            "κ_c",
            "κ_c, output bound |q| < κ_c",
            COORDINATE,
            Gt(0.0),
            Ge(3.2),
            true,
        ),
        num(
            "task.kappa_d",
            TASK,
            "κ_d",
            "κ_d, bound on |q_d|",
            COORDINATE,
            Ge(0.0),
            Ge(3.2),
            true,
        ),
        num(
            "task.delta",
            TASK,
            "δ",
            "δ, error-shaping constant",
            "",
            Gt(0.0),
            Ge(100.0),
            true,
        ),
    ];
}

impl SimParams {
    /// Every field of the group, with its label, unit and range.
    pub const FIELDS: &'static [FieldSpec] = &[
        FieldSpec {
            path: "sim.integrator",
            group: SIM,
            symbol: "",
            label: "integrator",
            unit: "",
            kind: FieldKind::Choice(Integrator::NAMES),
            min: None,
            max: None,
            per_joint: false,
        },
        num(
            "sim.dt",
            SIM,
            "dt",
            "dt, integrator step",
            "s",
            Ge(1e-7),
            Ge(0.1),
            false,
        ),
        num(
            "sim.t_f",
            SIM,
            "t_f",
            "t_f, horizon",
            "s",
            Gt(0.0),
            Ge(1e5),
            false,
        ),
        num("sim.out_dt", SIM, "", "output step", "s", Gt(0.0), Ge(1e3), false),
        num(
            "sim.rtol",
            SIM,
            "",
            "relative tolerance (ros2)",
            "",
            Ge(1e-12),
            Ge(0.1),
            false,
        ),
        num(
            "sim.atol",
            SIM,
            "",
            "absolute tolerance (ros2)",
            "",
            Ge(1e-15),
            Ge(0.1),
            false,
        ),
    ];
}

const TASK: &str = "Task and constraint";

/// The groups of controls the page opens at first: the gains a student tries
/// first and the task with its bounds.
pub const OPEN_GROUPS: [&str; 2] = [crate::control::neuroadaptive::GROUP, TASK];
const SIM: &str = "Horizon, step and integrator";

/// Everything a run depends on.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// A short name for the scenario.
    pub title: String,
    /// What the scenario is for, in a paragraph.
    pub description: String,
    pub plant: PlantModel,
    pub actuator: Actuator,
    pub disturbance: DisturbanceParams,
    pub task: Task,
    pub network: RbfParams,
    pub nussbaum: NussbaumParams,
    pub direct: DirectGains,
    pub indirect: IndirectGains,
    pub smc: SmcGains,
    pub sim: SimParams,
    /// The controller as a computer runs it; off (continuous time) by default.
    pub digital: DigitalParams,
}

/// Why a scenario was refused.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ScenarioError {
    /// The input could not be read as a scenario (wrong type, unknown key, bad JSON).
    #[error("{field}: {message}")]
    Parse { field: String, message: String },
    /// A value is outside what the model allows.
    #[error("{field} = {value} is not allowed: {allowed}")]
    Invalid {
        field: String,
        value: String,
        allowed: String,
    },
}

impl ScenarioError {
    /// The field the error is about, as a dotted path (`plant.m1`, `task.q0[1]`).
    pub fn field(&self) -> &str {
        match self {
            ScenarioError::Parse { field, .. } | ScenarioError::Invalid { field, .. } => field,
        }
    }

    fn invalid(field: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        ScenarioError::Invalid {
            field: field.into(),
            value: format_value(value),
            allowed: allowed.into(),
        }
    }
}

fn format_value(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        format!("{v} (not a finite number)")
    }
}

use crate::catalog::{num, Limit::Exclusive as Gt, Limit::Inclusive as Ge, COORDINATE, RATE};
pub use crate::catalog::{FieldKind, FieldSpec, Limit};
impl Scenario {
    /// Every field of this scenario, for its plant: the plant's own, then the shared
    /// groups, each list kept beside the struct it describes.
    pub fn fields(&self) -> impl Iterator<Item = &'static FieldSpec> {
        let own: &'static [FieldSpec] = match self.plant {
            PlantModel::TwoLinkArm(_) => TwoLinkArm::FIELDS,
            PlantModel::Vessel(_) => Vessel::FIELDS,
            PlantModel::NLinkArm(_) => NLinkArm::FIELDS,
        };
        own.iter().chain(
            [
                Actuator::FIELDS,
                Task::FIELDS,
                DirectGains::FIELDS,
                IndirectGains::FIELDS,
                RbfParams::FIELDS,
                NussbaumParams::FIELDS,
                SmcGains::FIELDS,
                DisturbanceParams::FIELDS,
                SimParams::FIELDS,
                DigitalParams::FIELDS,
            ]
            .into_iter()
            .flatten(),
        )
    }

    /// Degrees of freedom of the scenario's plant: the length of every per-DOF field.
    pub fn dofs(&self) -> usize {
        self.plant.dofs()
    }

    /// The default scenario of `plant`: the paper's Section IV for the arm; for
    /// another plant, its own parameters, task and limits with the paper's gains.
    pub fn default_for(plant: PlantModel) -> Scenario {
        match plant {
            PlantModel::TwoLinkArm(_) => Scenario {
                plant,
                ..Scenario::default()
            },
            PlantModel::Vessel(_) => {
                let d = vessel::DEFAULTS;
                Scenario {
                    plant,
                    actuator: Actuator {
                        tau_m: d.tau_m.to_vec(),
                        ..Actuator::default()
                    },
                    disturbance: DisturbanceParams {
                        v: d.noise.to_vec(),
                        ..DisturbanceParams::default()
                    },
                    task: Task {
                        q0: d.q0.to_vec(),
                        dq0: vec![0.0; vessel::DOF],
                        kappa_c: d.kappa_c.to_vec(),
                        kappa_d: d.kappa_d.to_vec(),
                        delta: vec![0.3; vessel::DOF],
                    },
                    sim: SimParams {
                        t_f: d.t_f,
                        ..SimParams::default()
                    },
                    ..Scenario::default()
                }
            }
            PlantModel::NLinkArm(ref arm) => {
                let (d, n) = (nlink::DEFAULTS, arm.links);
                let q0 = NLinkArm::reference_start(n).iter().map(|q| q + d.e0).collect();
                Scenario {
                    actuator: Actuator {
                        tau_m: vec![d.tau_m; n],
                        ..Actuator::default()
                    },
                    disturbance: DisturbanceParams {
                        v: (0..n).map(|i| d.noise[i % 2]).collect(),
                        ..DisturbanceParams::default()
                    },
                    task: Task {
                        q0,
                        dq0: vec![0.0; n],
                        kappa_c: vec![d.kappa_c; n],
                        kappa_d: vec![d.kappa_d; n],
                        delta: vec![0.3; n],
                    },
                    plant,
                    ..Scenario::default()
                }
            }
        }
    }

    /// Reads a scenario from JSON; omitted fields keep the defaults of the plant
    /// the JSON names in `plant.model` (the arm when it names none). The result is
    /// validated.
    pub fn from_json(text: &str) -> Result<Self, ScenarioError> {
        let located = |e: serde_path_to_error::Error<serde_json::Error>| {
            let path = e.path().to_string();
            ScenarioError::Parse {
                field: if path == "." { "scenario".into() } else { path },
                message: e.into_inner().to_string(),
            }
        };
        let de = &mut serde_json::Deserializer::from_str(text);
        let given: serde_json::Value = serde_path_to_error::deserialize(de).map_err(located)?;
        let plant = given
            .pointer("/plant/model")
            .and_then(serde_json::Value::as_str)
            .and_then(PlantModel::from_name)
            .unwrap_or_default();
        let mut tree =
            serde_json::to_value(Scenario::default_for(plant)).expect("a scenario always serialises");
        merge(&mut tree, given);
        // The plant is read on its own: serde reads a tagged enum through a buffer
        // that forgets where inside it an error was.
        let plant = tree.as_object_mut().and_then(|fields| fields.remove("plant"));
        let mut scenario: Scenario = serde_path_to_error::deserialize(tree).map_err(located)?;
        if let Some(plant) = plant {
            scenario.plant = PlantModel::from_tree(plant)?;
        }
        scenario.validate()?;
        Ok(scenario)
    }

    /// The scenario as pretty JSON, every field written out.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scenario always serialises")
    }
}

/// Lays `given` over `base`: objects key by key, anything else replaced whole.
fn merge(base: &mut serde_json::Value, given: serde_json::Value) {
    match (base, given) {
        (serde_json::Value::Object(base), serde_json::Value::Object(given)) => {
            for (key, value) in given {
                match base.get_mut(&key) {
                    Some(slot) => merge(slot, value),
                    None => {
                        base.insert(key, value);
                    }
                }
            }
        }
        (slot, given) => *slot = given,
    }
}
