//! Ensembles over plant uncertainty: a perturbation spec per group of fields, and
//! the members it draws. Member k is a pure function of the definition and k (its
//! random factors come from a ChaCha key made of the draw seed, k and an attempt
//! counter), so any member can be drawn on its own.

use std::fmt;
use std::str::FromStr;

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use thiserror::Error;

use crate::catalog::FieldKind;
use crate::scenario::{Scenario, ScenarioError};

/// Draws of one member tried before it is reported as an error.
pub const MAX_ATTEMPTS: u32 = 100;
/// Most members one ensemble may have.
pub const MAX_MEMBERS: u64 = 100_000;

/// A group of scenario fields perturbed together.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Group {
    /// Every numeric parameter of the scenario's plant (`plant.*`).
    Plant,
    /// The actuator limits `actuator.tau_m`.
    Actuator,
    /// The noise amplitudes `disturbance.v`.
    Disturbance,
}

impl Group {
    pub const ALL: [Group; 3] = [Group::Plant, Group::Actuator, Group::Disturbance];

    pub fn name(self) -> &'static str {
        match self {
            Group::Plant => "plant",
            Group::Actuator => "actuator",
            Group::Disturbance => "disturbance",
        }
    }

    /// What the group holds, as a form labels it.
    pub fn label(self) -> &'static str {
        match self {
            Group::Plant => "Plant parameters",
            Group::Actuator => "Actuator limits τ_m",
            Group::Disturbance => "Noise amplitudes v",
        }
    }

    /// Whether the catalog field `path` belongs to the group.
    fn holds(self, path: &str) -> bool {
        match self {
            Group::Plant => path.starts_with("plant."),
            Group::Actuator => path == "actuator.tau_m",
            Group::Disturbance => path == "disturbance.v",
        }
    }
}

/// How a relative factor is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Law {
    /// u uniform on [-1, 1): the value stays within ±p of nominal.
    Uniform,
    /// u standard normal: p is the relative standard deviation.
    Normal,
}

impl Law {
    pub const ALL: [Law; 2] = [Law::Uniform, Law::Normal];

    /// The name a perturbation's spec uses (`normal:5%`; uniform is the default).
    pub fn name(self) -> &'static str {
        match self {
            Law::Uniform => "uniform",
            Law::Normal => "normal",
        }
    }

    /// What the level means under the law, as a form labels it.
    pub fn label(self) -> &'static str {
        match self {
            Law::Uniform => "% uniform (±)",
            Law::Normal => "% normal (sd)",
        }
    }
}

/// One group's perturbation: each of its values is multiplied by 1 + p·u.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Perturbation {
    pub group: Group,
    /// The level p as a fraction (0.1 for 10 %), in (0, 1].
    pub level: f64,
    pub law: Law,
}

/// The form a perturbation is written in, for error messages and help.
pub const SYNTAX: &str =
    "GROUP=P% or GROUP=normal:P%, GROUP one of plant, actuator, disturbance, P in (0, 100]";

/// Why a perturbation spec was refused.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("{given}: {why} (write {SYNTAX})")]
pub struct SpecError {
    pub given: String,
    pub why: String,
}

impl FromStr for Perturbation {
    type Err = SpecError;

    /// Reads `plant=10%` (uniform ±10 %) or `plant=normal:10%` (10 % standard
    /// deviation); `uniform:` may be written too.
    fn from_str(given: &str) -> Result<Self, SpecError> {
        let fail = |why: String| SpecError {
            given: given.into(),
            why,
        };
        let (group, spec) = given.split_once('=').ok_or_else(|| fail("no '='".into()))?;
        let group = Group::ALL
            .into_iter()
            .find(|g| g.name() == group.trim())
            .ok_or_else(|| fail(format!("unknown group {:?}", group.trim())))?;
        let (law, level) = match spec.trim().split_once(':') {
            Some(("normal", level)) => (Law::Normal, level),
            Some(("uniform", level)) => (Law::Uniform, level),
            Some((law, _)) => return Err(fail(format!("unknown distribution {law:?}"))),
            None => (Law::Uniform, spec.trim()),
        };
        let number = level
            .strip_suffix('%')
            .ok_or_else(|| fail(format!("the level {level:?} needs a % sign")))?;
        let p: f64 = number
            .parse()
            .map_err(|_| fail(format!("the level {number:?} is not a number")))?;
        if !(p > 0.0 && p <= 100.0) {
            return Err(fail(format!("the level {p} % is outside (0, 100] %")));
        }
        Ok(Perturbation {
            group,
            level: p / 100.0,
            law,
        })
    }
}

impl fmt::Display for Perturbation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = 100.0 * self.level;
        match self.law {
            Law::Uniform => write!(f, "{} uniform ±{p} %", self.group.name()),
            Law::Normal => write!(f, "{} normal, standard deviation {p} %", self.group.name()),
        }
    }
}

/// Which noise seed each member gets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Seeds {
    /// Member k gets seed first + k.
    From(u64),
    /// Every member keeps the base scenario's seed.
    Fixed,
}

/// Why an ensemble or one of its members could not be made.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum EnsembleError {
    #[error("{0}")]
    Spec(#[from] SpecError),
    #[error("the group {0} is perturbed twice")]
    Repeated(&'static str),
    #[error("the ensemble needs between 1 and {MAX_MEMBERS} members, not {0}")]
    Size(u64),
    #[error(
        "the noise seeds {first} to {first} + {size} - 1 pass the largest seed {}",
        u64::MAX
    )]
    SeedOverflow { first: u64, size: u64 },
    /// Every draw of a member left a field outside its range; `last` is the last
    /// draw's error, naming the field.
    #[error("member {member}: none of {MAX_ATTEMPTS} draws gave a valid scenario; the last: {last}")]
    NoValidDraw { member: u64, last: ScenarioError },
}

/// An ensemble's definition: a base scenario, its size, the members' seeds and
/// the perturbations (at most one per group).
#[derive(Clone, Debug, PartialEq)]
pub struct Ensemble {
    base: Scenario,
    size: u64,
    seeds: Seeds,
    draw_seed: u64,
    perturbations: Vec<Perturbation>,
}

/// One member: its index, its scenario and the values drawn for it, as
/// (field path, value) in catalog order, per-DOF fields as `path[i]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Member {
    pub k: u64,
    pub scenario: Scenario,
    pub drawn: Vec<(String, f64)>,
}

impl Ensemble {
    /// Checks the definition; `base` is assumed valid. The perturbations are kept
    /// in group order whatever order they came in.
    pub fn new(
        base: Scenario,
        size: u64,
        seeds: Seeds,
        draw_seed: u64,
        mut perturbations: Vec<Perturbation>,
    ) -> Result<Self, EnsembleError> {
        if !(1..=MAX_MEMBERS).contains(&size) {
            return Err(EnsembleError::Size(size));
        }
        if let Seeds::From(first) = seeds {
            if first.checked_add(size - 1).is_none() {
                return Err(EnsembleError::SeedOverflow { first, size });
            }
        }
        perturbations.sort_by_key(|p| p.group);
        if let Some(w) = perturbations.windows(2).find(|w| w[0].group == w[1].group) {
            return Err(EnsembleError::Repeated(w[0].group.name()));
        }
        Ok(Self {
            base,
            size,
            seeds,
            draw_seed,
            perturbations,
        })
    }

    pub fn size(&self) -> u64 {
        self.size
    }

    pub fn base(&self) -> &Scenario {
        &self.base
    }

    pub fn perturbations(&self) -> &[Perturbation] {
        &self.perturbations
    }

    /// The definition in one line, for a summary.
    pub fn describe(&self) -> String {
        let seeds = match self.seeds {
            Seeds::From(first) => format!("noise seeds {first}-{}", first + (self.size - 1)),
            Seeds::Fixed => format!("noise seed {} for every member", self.base.disturbance.seed),
        };
        let perturbed: Vec<String> = self.perturbations.iter().map(|p| p.to_string()).collect();
        let perturbed = if perturbed.is_empty() {
            "nothing perturbed".into()
        } else {
            format!(
                "perturbed: {} (draw seed {})",
                perturbed.join(", "),
                self.draw_seed
            )
        };
        format!("{} members, {seeds}; {perturbed}", self.size)
    }

    /// Member `k`: the base with its seed and, for each perturbed group, every
    /// value v of the group's fields replaced by v·(1 + p·u), one u per element. A
    /// draw the scenario's validation refuses is drawn again with the next attempt
    /// counter, so the members follow the law truncated to the valid scenarios.
    pub fn member(&self, k: u64) -> Result<Member, EnsembleError> {
        let mut base = self.base.clone();
        if let Seeds::From(first) = self.seeds {
            base.disturbance.seed = first.saturating_add(k);
        }
        if self.perturbations.is_empty() {
            return Ok(Member {
                k,
                scenario: base,
                drawn: Vec::new(),
            });
        }
        let tree = serde_json::to_value(&base).expect("a scenario always serialises");
        let mut last = None;
        for attempt in 0..MAX_ATTEMPTS {
            let (drawn_tree, drawn) = self.draw(&base, tree.clone(), k, attempt);
            let scenario = serde_json::from_value::<Scenario>(drawn_tree)
                .map_err(|e| ScenarioError::Parse {
                    field: "scenario".into(),
                    message: e.to_string(),
                })
                .and_then(|s| s.validate().map(|()| s));
            match scenario {
                Ok(scenario) => return Ok(Member { k, scenario, drawn }),
                Err(e) => last = Some(e),
            }
        }
        Err(EnsembleError::NoValidDraw {
            member: k,
            last: last.expect("at least one attempt"),
        })
    }

    /// One draw of member `k`'s values into the JSON tree of `base`. Each group
    /// reads its own ChaCha stream, so a group's draws do not depend on which other
    /// groups are perturbed.
    fn draw(
        &self,
        base: &Scenario,
        mut tree: serde_json::Value,
        k: u64,
        attempt: u32,
    ) -> (serde_json::Value, Vec<(String, f64)>) {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&self.draw_seed.to_le_bytes());
        key[8..16].copy_from_slice(&k.to_le_bytes());
        key[16..20].copy_from_slice(&attempt.to_le_bytes());
        let mut drawn = Vec::new();
        for p in &self.perturbations {
            let mut rng = ChaCha8Rng::from_seed(key);
            rng.set_stream(p.group as u64);
            let fields = base
                .fields()
                .filter(|f| f.kind == FieldKind::Number && p.group.holds(f.path));
            for spec in fields {
                let pointer = format!("/{}", spec.path.replace('.', "/"));
                let Some(slot) = tree.pointer_mut(&pointer) else {
                    continue;
                };
                let mut scale = |v: &mut serde_json::Value, name: String| {
                    if let Some(x) = v.as_f64() {
                        let value = x * (1.0 + p.level * factor(&mut rng, p.law));
                        *v = value.into();
                        drawn.push((name, value));
                    }
                };
                match slot {
                    serde_json::Value::Array(items) => {
                        for (i, v) in items.iter_mut().enumerate() {
                            scale(v, format!("{}[{i}]", spec.path));
                        }
                    }
                    v => scale(v, spec.path.to_string()),
                }
            }
        }
        (tree, drawn)
    }
}

/// One random u of `law` from the stream.
fn factor(rng: &mut ChaCha8Rng, law: Law) -> f64 {
    let unit = |bits: u64| (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    match law {
        Law::Uniform => 2.0 * unit(rng.next_u64()) - 1.0,
        Law::Normal => {
            // Box-Muller; 1 - unit is in (0, 1], so the logarithm is finite.
            let u1 = 1.0 - unit(rng.next_u64());
            let u2 = unit(rng.next_u64());
            (-2.0 * libm::log(u1)).sqrt() * libm::cos(2.0 * core::f64::consts::PI * u2)
        }
    }
}
