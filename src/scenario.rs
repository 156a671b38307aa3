//! The configuration of a run: one serde type holding every parameter of the model
//! spec, whose defaults are the paper's Section IV as printed (the `paper-printed`
//! preset). The same JSON shape is read by the CLI, the WASM bindings and the page;
//! any field left out keeps its default. [`Scenario::from_json`] and
//! [`Scenario::validate`] turn bad input into a [`ScenarioError`] naming the field.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::control::neuroadaptive::{DirectGains, IndirectGains};
use crate::control::nussbaum::NussbaumParams;
use crate::control::rbf::RbfParams;
use crate::control::smc::SmcGains;
use crate::model::actuator::Actuator;
use crate::model::disturbance::DisturbanceParams;
use crate::model::vessel::Vessel;
use crate::model::{two_link, vessel, Plant, PlantVisitor, TwoLinkArm};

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
    /// laws, forward Euler at dt/40 for the discontinuous sliding-mode law.
    Auto,
}

impl Integrator {
    /// The method that runs a scheme: `Auto` resolved by whether its law is smooth.
    pub fn for_law(self, discontinuous: bool) -> Integrator {
        match self {
            Integrator::Auto if discontinuous => Integrator::Euler,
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

/// The plant a scenario simulates, picked by `plant.model`, with its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum PlantModel {
    /// The paper's two-link arm (the default).
    TwoLinkArm(TwoLinkArm),
    /// A three-degree-of-freedom surface vessel (CyberShip II).
    Vessel(Vessel),
}

impl Default for PlantModel {
    fn default() -> Self {
        PlantModel::TwoLinkArm(TwoLinkArm::default())
    }
}

impl PlantModel {
    /// The names `plant.model` takes, in the order the page lists them.
    pub const NAMES: [&'static str; 2] = ["two_link_arm", "vessel"];

    /// The name of this plant in files and URLs.
    pub fn name(&self) -> &'static str {
        match self {
            PlantModel::TwoLinkArm(_) => Self::NAMES[0],
            PlantModel::Vessel(_) => Self::NAMES[1],
        }
    }

    /// The plant called `name` with its default parameters.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "two_link_arm" => Some(PlantModel::TwoLinkArm(TwoLinkArm::default())),
            "vessel" => Some(PlantModel::Vessel(Vessel::default())),
            _ => None,
        }
    }

    /// Reads the plant from its JSON object, naming the field of any error as
    /// `plant.<key>`.
    fn from_tree(tree: serde_json::Value) -> Result<Self, ScenarioError> {
        let parse = |field: &str, message: String| ScenarioError::Parse {
            field: field.into(),
            message,
        };
        let serde_json::Value::Object(mut fields) = tree else {
            return Err(parse(
                "plant",
                format!("invalid type: {tree}, expected an object"),
            ));
        };
        let model = match fields.remove("model") {
            Some(serde_json::Value::String(name)) => name,
            other => {
                return Err(parse(
                    "plant.model",
                    format!(
                        "expected one of {}, got {}",
                        Self::NAMES.join(", "),
                        other.unwrap_or_default()
                    ),
                ))
            }
        };
        let body = serde_json::Value::Object(fields);
        match model.as_str() {
            "two_link_arm" => Ok(PlantModel::TwoLinkArm(read_plant(body)?)),
            "vessel" => Ok(PlantModel::Vessel(read_plant(body)?)),
            _ => Err(parse(
                "plant.model",
                format!(
                    "unknown plant {model:?}; choose one of {}",
                    Self::NAMES.join(", ")
                ),
            )),
        }
    }

    /// Hands the plant to `visitor` as the type it is, with its N.
    pub fn accept<V: PlantVisitor>(&self, visitor: V) -> V::Output {
        match self {
            PlantModel::TwoLinkArm(p) => visitor.visit::<{ two_link::DOF }, _>(p),
            PlantModel::Vessel(p) => visitor.visit::<{ vessel::DOF }, _>(p),
        }
    }

    /// The plant in words, for the page's selector.
    pub fn label(&self) -> &'static str {
        match self {
            PlantModel::TwoLinkArm(_) => "Two-link arm (the paper's)",
            PlantModel::Vessel(_) => "Surface vessel (CyberShip II)",
        }
    }

    /// How its degrees of freedom are named.
    pub fn dof_names(&self) -> &'static [crate::catalog::Dof] {
        match self {
            PlantModel::TwoLinkArm(_) => &two_link::DOFS,
            PlantModel::Vessel(_) => &vessel::DOFS,
        }
    }

    /// Whether the paper's Table 1 speaks of this plant (the arm only).
    pub fn in_the_paper(&self) -> bool {
        matches!(self, PlantModel::TwoLinkArm(_))
    }

    /// Degrees of freedom of the plant.
    pub fn dofs(&self) -> usize {
        match self {
            PlantModel::TwoLinkArm(_) => two_link::DOF,
            PlantModel::Vessel(_) => vessel::DOF,
        }
    }
}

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

pub use crate::catalog::{num, FieldKind, FieldSpec, Limit, COORDINATE, EFFORT, RATE};

use Limit::{Exclusive as Gt, Inclusive as Ge};

const PLANT: &str = "Plant and actuator";
const TASK: &str = "Task and constraint";
const GAINS: &str = "Direct and indirect gains";
const NETWORK: &str = "RBF network";
const NUSSBAUM: &str = "Nussbaum gain";
const SMC: &str = "Sliding-mode gains";
const DISTURBANCE: &str = "Disturbance and seed";
const SIM: &str = "Horizon, step and integrator";

/// Every field of the scenario with its allowed range, in display order.
pub const FIELDS: &[FieldSpec] = &[
    num(
        "plant.m1",
        PLANT,
        "m1, mass of link 1",
        "kg",
        Gt(0.0),
        Ge(100.0),
        false,
    ),
    num(
        "plant.m2",
        PLANT,
        "m2, mass of link 2",
        "kg",
        Gt(0.0),
        Ge(100.0),
        false,
    ),
    num(
        "plant.L1",
        PLANT,
        "L1, length of link 1",
        "m",
        Gt(0.0),
        Ge(10.0),
        false,
    ),
    num(
        "plant.L2",
        PLANT,
        "L2, length of link 2 (drawing only)",
        "m",
        Gt(0.0),
        Ge(10.0),
        false,
    ),
    num(
        "plant.l1",
        PLANT,
        "l1, joint 1 to centre of mass of link 1",
        "m",
        Gt(0.0),
        Ge(10.0),
        false,
    ),
    num(
        "plant.l2",
        PLANT,
        "l2, joint 2 to centre of mass of link 2",
        "m",
        Gt(0.0),
        Ge(10.0),
        false,
    ),
    num(
        "plant.mu1",
        PLANT,
        "μ1, inertia of link 1",
        "kg·m²",
        Gt(0.0),
        Ge(100.0),
        false,
    ),
    num(
        "plant.mu2",
        PLANT,
        "μ2, inertia of link 2",
        "kg·m²",
        Gt(0.0),
        Ge(100.0),
        false,
    ),
    num(
        "plant.g",
        PLANT,
        "g, gravitational acceleration",
        "m/s²",
        Ge(0.0),
        Ge(100.0),
        false,
    ),
    num(
        "actuator.tau_m",
        PLANT,
        "τ_m, force or torque limit",
        EFFORT,
        Gt(0.0),
        Ge(1e4),
        true,
    ),
    FieldSpec {
        path: "actuator.model",
        group: PLANT,
        label: "actuator model",
        unit: "",
        kind: FieldKind::Choice(&["saturation", "erf"]),
        min: None,
        max: None,
        per_joint: false,
    },
    num(
        "task.q0",
        TASK,
        "q(0), initial position",
        COORDINATE,
        Ge(-3.2),
        Ge(3.2),
        true,
    ),
    num(
        "task.dq0",
        TASK,
        "q̇(0), initial rate",
        RATE,
        Ge(-100.0),
        Ge(100.0),
        true,
    ),
    num(
        "task.kappa_c",
        TASK,
        "κ_c, output bound |q| < κ_c",
        COORDINATE,
        Gt(0.0),
        Ge(3.2),
        true,
    ),
    num(
        "task.kappa_d",
        TASK,
        "κ_d, bound on |q_d|",
        COORDINATE,
        Ge(0.0),
        Ge(3.2),
        true,
    ),
    num(
        "task.delta",
        TASK,
        "δ, error-shaping constant",
        "",
        Gt(0.0),
        Ge(100.0),
        true,
    ),
    num("direct.k", GAINS, "k, direct gain", "", Gt(0.0), Ge(1e6), false),
    num(
        "direct.rho",
        GAINS,
        "ρ, direct learning rate",
        "",
        Gt(0.0),
        Ge(1e6),
        false,
    ),
    num(
        "direct.sigma",
        GAINS,
        "σ, direct leakage",
        "1/s",
        Gt(0.0),
        Ge(1e3),
        false,
    ),
    num(
        "direct.theta0",
        GAINS,
        "Θ̂(0), direct initial estimate",
        "",
        Ge(0.0),
        Ge(1e6),
        false,
    ),
    num(
        "indirect.k1",
        GAINS,
        "k1, indirect gain",
        "",
        Gt(0.0),
        Ge(1e6),
        false,
    ),
    num(
        "indirect.rho_bar",
        GAINS,
        "ρ̄, indirect learning rate",
        "",
        Gt(0.0),
        Ge(1e6),
        false,
    ),
    num(
        "indirect.sigma_bar",
        GAINS,
        "σ̄, indirect leakage",
        "1/s",
        Gt(0.0),
        Ge(1e3),
        false,
    ),
    num(
        "indirect.theta0",
        GAINS,
        "θ̂(0), indirect initial estimate",
        "",
        Ge(0.0),
        Ge(1e6),
        false,
    ),
    FieldSpec {
        path: "network.ell",
        group: NETWORK,
        label: "ℓ, nodes per network",
        unit: "",
        kind: FieldKind::Integer,
        min: Some(Ge(2.0)),
        max: Some(Ge(1000.0)),
        per_joint: false,
    },
    num(
        "network.width",
        NETWORK,
        "b, node width",
        "",
        Gt(0.0),
        Ge(100.0),
        false,
    ),
    num(
        "network.center_min",
        NETWORK,
        "a_1, first centre coordinate",
        "",
        Ge(-100.0),
        Ge(100.0),
        false,
    ),
    num(
        "network.center_max",
        NETWORK,
        "a_ℓ, last centre coordinate",
        "",
        Ge(-100.0),
        Ge(100.0),
        false,
    ),
    FieldSpec {
        path: "nussbaum.function",
        group: NUSSBAUM,
        label: "N(ζ), Nussbaum function",
        unit: "",
        kind: FieldKind::Choice(&["zeta2_cos", "zeta2_sin", "exp_cos"]),
        min: None,
        max: None,
        per_joint: false,
    },
    num(
        "nussbaum.zeta0",
        NUSSBAUM,
        "ζ(0), initial Nussbaum variable",
        "",
        Ge(-1e3),
        Ge(1e3),
        false,
    ),
    num(
        "smc.lambda",
        SMC,
        "λ, sliding-surface gain",
        "",
        Gt(0.0),
        Ge(1e3),
        false,
    ),
    num(
        "smc.gamma",
        SMC,
        "γ, sliding-surface exponent",
        "",
        Gt(0.0),
        Gt(1.0),
        false,
    ),
    num("smc.A", SMC, "A, reaching gain", "N·m", Ge(0.0), Ge(1e4), false),
    num("smc.h", SMC, "h, reaching exponent", "", Gt(0.0), Gt(1.0), false),
    num(
        "smc.Phi",
        SMC,
        "Φ, weight learning rate",
        "",
        Ge(0.0),
        Ge(1e4),
        false,
    ),
    num(
        "smc.b_delta",
        SMC,
        "b_δ, robust gain",
        "N·m",
        Ge(0.0),
        Ge(1e4),
        false,
    ),
    FieldSpec {
        path: "disturbance.deterministic",
        group: DISTURBANCE,
        label: "τ_det, deterministic disturbance on",
        unit: "",
        kind: FieldKind::Bool,
        min: None,
        max: None,
        per_joint: false,
    },
    num(
        "disturbance.v",
        DISTURBANCE,
        "v, noise amplitude",
        EFFORT,
        Ge(0.0),
        Ge(100.0),
        true,
    ),
    num(
        "disturbance.h_w",
        DISTURBANCE,
        "h_w, noise grid period",
        "s",
        Ge(1e-5),
        Ge(1.0),
        false,
    ),
    FieldSpec {
        path: "disturbance.seed",
        group: DISTURBANCE,
        label: "seed of the noise generator",
        unit: "",
        kind: FieldKind::Integer,
        min: Some(Ge(0.0)),
        max: Some(Ge(9007199254740991.0)),
        per_joint: false,
    },
    FieldSpec {
        path: "sim.integrator",
        group: SIM,
        label: "integrator",
        unit: "",
        kind: FieldKind::Choice(&["rk4", "euler", "ros2", "auto"]),
        min: None,
        max: None,
        per_joint: false,
    },
    num(
        "sim.dt",
        SIM,
        "dt, integrator step",
        "s",
        Ge(1e-7),
        Ge(0.1),
        false,
    ),
    num("sim.t_f", SIM, "t_f, horizon", "s", Gt(0.0), Ge(1e5), false),
    num("sim.out_dt", SIM, "output step", "s", Gt(0.0), Ge(1e3), false),
    num(
        "sim.rtol",
        SIM,
        "relative tolerance (ros2)",
        "",
        Ge(1e-12),
        Ge(0.1),
        false,
    ),
    num(
        "sim.atol",
        SIM,
        "absolute tolerance (ros2)",
        "",
        Ge(1e-15),
        Ge(0.1),
        false,
    ),
];

fn describe_range(spec: &FieldSpec, unit: &str) -> String {
    let lo = match spec.min {
        Some(Ge(v)) => format!("≥ {v}"),
        Some(Gt(v)) => format!("> {v}"),
        None => String::new(),
    };
    let hi = match spec.max {
        Some(Ge(v)) => format!("≤ {v}"),
        Some(Gt(v)) => format!("< {v}"),
        None => String::new(),
    };
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    let whole = if spec.kind == FieldKind::Integer {
        "a whole number "
    } else {
        ""
    };
    format!("must be {whole}{lo} and {hi}{unit}")
}

fn in_range(spec: &FieldSpec, v: f64) -> bool {
    let lo = match spec.min {
        Some(Ge(m)) => v >= m,
        Some(Gt(m)) => v > m,
        None => true,
    };
    let hi = match spec.max {
        Some(Ge(m)) => v <= m,
        Some(Gt(m)) => v < m,
        None => true,
    };
    let whole = spec.kind != FieldKind::Integer || v.fract() == 0.0;
    v.is_finite() && lo && hi && whole
}

/// Whether `x` is a whole multiple of `step`, to rounding.
fn is_multiple(x: f64, step: f64) -> bool {
    let n = (x / step).round();
    n >= 1.0 && (n * step - x).abs() <= 1e-9 * x.abs().max(step)
}

impl Scenario {
    /// Every field of this scenario, for its plant: the shared groups and the
    /// plant's own.
    pub fn fields(&self) -> impl Iterator<Item = &'static FieldSpec> {
        let own: &'static [FieldSpec] = match self.plant {
            PlantModel::TwoLinkArm(_) => &[],
            PlantModel::Vessel(_) => vessel::FIELDS,
        };
        let arm = matches!(self.plant, PlantModel::TwoLinkArm(_));
        FIELDS
            .iter()
            .filter(move |f| arm || !f.path.starts_with("plant."))
            .chain(own)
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

    /// Checks every field against [`FIELDS`] and the rules that tie fields together.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        for (name, text) in [("title", &self.title), ("description", &self.description)] {
            let len = text.chars().count();
            if len > MAX_TEXT {
                return Err(ScenarioError::Invalid {
                    field: name.into(),
                    value: format!("a text of {len} characters"),
                    allowed: format!("must be at most {MAX_TEXT} characters"),
                });
            }
        }
        let tree = serde_json::to_value(self).expect("a scenario always serialises");
        for spec in self.fields().filter(|s| s.min.is_some() || s.max.is_some()) {
            let pointer = format!("/{}", spec.path.replace('.', "/"));
            let values: Vec<f64> = match tree.pointer(&pointer) {
                Some(serde_json::Value::Array(items)) => items.iter().map(number).collect(),
                Some(v) => vec![number(v)],
                None => continue,
            };
            if spec.per_joint && values.len() != self.dofs() {
                return Err(ScenarioError::Invalid {
                    field: spec.path.into(),
                    value: tree.pointer(&pointer).map_or_else(String::new, |v| v.to_string()),
                    allowed: format!(
                        "needs {} values, one per degree of freedom of the plant",
                        self.dofs()
                    ),
                });
            }
            for (i, &v) in values.iter().enumerate() {
                if !in_range(spec, v) {
                    let field = if spec.per_joint {
                        format!("{}[{i}]", spec.path)
                    } else {
                        spec.path.to_string()
                    };
                    let unit = spec.unit_of(self.plant.dof_names(), i);
                    return Err(ScenarioError::invalid(field, v, describe_range(spec, &unit)));
                }
            }
        }
        self.validate_relations()
    }

    fn validate_relations(&self) -> Result<(), ScenarioError> {
        let t = &self.task;
        for i in 0..self.dofs() {
            if t.kappa_c[i] <= t.kappa_d[i] {
                return Err(ScenarioError::invalid(
                    format!("task.kappa_c[{i}]"),
                    t.kappa_c[i],
                    format!(
                        "must be > task.kappa_d[{i}] = {} (the error bound κ = κ_c - κ_d must be positive)",
                        t.kappa_d[i]
                    ),
                ));
            }
        }
        if let PlantModel::Vessel(v) = &self.plant {
            if let Some((field, why)) = v.inertia_problem() {
                return Err(ScenarioError::Invalid {
                    field: field.into(),
                    value: "this value".into(),
                    allowed: why,
                });
            }
        }
        let n = &self.network;
        if n.center_max <= n.center_min {
            return Err(ScenarioError::invalid(
                "network.center_max",
                n.center_max,
                format!("must be > network.center_min = {}", n.center_min),
            ));
        }
        let s = &self.sim;
        if s.dt > s.t_f {
            return Err(ScenarioError::invalid(
                "sim.dt",
                s.dt,
                format!("must be ≤ the horizon sim.t_f = {} s", s.t_f),
            ));
        }
        let steps = s.t_f / s.dt;
        if steps > MAX_STEPS {
            return Err(ScenarioError::invalid(
                "sim.t_f",
                s.t_f,
                format!(
                    "t_f / dt = {steps:.0} steps is more than the limit of {MAX_STEPS:.0}: shorten t_f to ≤ {} s or raise dt",
                    MAX_STEPS * s.dt
                ),
            ));
        }
        if !is_multiple(s.t_f, s.dt) {
            return Err(ScenarioError::invalid(
                "sim.t_f",
                s.t_f,
                format!("must be a whole multiple of sim.dt = {} s", s.dt),
            ));
        }
        if !is_multiple(s.out_dt, s.dt) {
            return Err(ScenarioError::invalid(
                "sim.out_dt",
                s.out_dt,
                format!("must be a whole multiple of sim.dt = {} s", s.dt),
            ));
        }
        let noisy = self.disturbance.v.iter().any(|&v| v != 0.0);
        if s.integrator != Integrator::Rk4 && noisy && !is_multiple(self.disturbance.h_w, s.dt) {
            return Err(ScenarioError::invalid(
                "sim.dt",
                s.dt,
                format!(
                    "must divide the noise grid period disturbance.h_w = {} s for the {:?} integrator, so that its steps land on the cell edges",
                    self.disturbance.h_w,
                    s.integrator
                ),
            ));
        }
        let points = s.t_f / s.out_dt;
        if points > MAX_OUTPUT_POINTS {
            return Err(ScenarioError::invalid(
                "sim.out_dt",
                s.out_dt,
                format!(
                    "t_f / out_dt = {points:.0} output points is more than the limit of {MAX_OUTPUT_POINTS:.0}: raise out_dt to ≥ {} s",
                    s.t_f / MAX_OUTPUT_POINTS
                ),
            ));
        }
        Ok(())
    }

    /// Checks Assumption 3 / Lemma 7 for a constrained scheme: |e1,i(0)| < κ_i.
    pub fn validate_initial_error(&self, scheme_name: &str) -> Result<(), ScenarioError> {
        struct Start;
        impl PlantVisitor for Start {
            type Output = Vec<f64>;
            fn visit<const N: usize, P: Plant<N> + Clone>(self, plant: &P) -> Vec<f64> {
                plant.reference(0.0).q.as_slice().to_vec()
            }
        }
        let qd0 = self.plant.accept(Start);
        let kappa = self.task.kappa();
        for i in 0..self.dofs() {
            let e = self.task.q0[i] - qd0[i];
            if e.abs() >= kappa[i] {
                return Err(ScenarioError::invalid(
                    format!("task.q0[{i}]"),
                    self.task.q0[i],
                    format!(
                        "the initial error |q0 - q_d(0)| = {:.4} rad must be < κ = κ_c - κ_d = {:.4} rad for the constrained scheme {scheme_name}",
                        e.abs(),
                        kappa[i]
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// A plant's parameters from the JSON object of `plant` (without its `model`).
fn read_plant<T: serde::de::DeserializeOwned>(body: serde_json::Value) -> Result<T, ScenarioError> {
    serde_path_to_error::deserialize(body).map_err(|e| {
        let path = e.path().to_string();
        ScenarioError::Parse {
            field: if path == "." {
                "plant".into()
            } else {
                format!("plant.{path}")
            },
            message: e.into_inner().to_string(),
        }
    })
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

fn number(v: &serde_json::Value) -> f64 {
    // serde_json writes NaN and ±∞ as null.
    v.as_f64().unwrap_or(f64::NAN)
}
