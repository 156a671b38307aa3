//! The list of plants a scenario can simulate (`plant.model`): each one's name,
//! label, degrees of freedom, how the page's animation draws it, and the handing
//! of it to the simulation compiled for its N.

use serde::{Deserialize, Serialize};

use super::ScenarioError;
use crate::model::nlink::{self, NLinkArm};
use crate::model::vessel::Vessel;
use crate::model::{two_link, vessel, Plant, PlantVisitor, TwoLinkArm};

/// The plant a scenario simulates, picked by `plant.model`, with its parameters.
/// In JSON an object whose `model` names the plant and whose other keys are its
/// parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum PlantModel {
    /// The paper's two-link arm (the default).
    TwoLinkArm(TwoLinkArm),
    /// A three-degree-of-freedom surface vessel (CyberShip II).
    Vessel(Vessel),
    /// A planar arm of 2 to 8 links (`nlink_arm_N`, N its links).
    NLinkArm(NLinkArm),
}

impl Default for PlantModel {
    fn default() -> Self {
        PlantModel::TwoLinkArm(TwoLinkArm::default())
    }
}

/// The n-link arm's labels, by its number of links from 2.
const NLINK_LABELS: [&str; nlink::MAX_LINKS - 1] = [
    "Planar arm, 2 links",
    "Planar arm, 3 links",
    "Planar arm, 4 links",
    "Planar arm, 5 links",
    "Planar arm, 6 links",
    "Planar arm, 7 links",
    "Planar arm, 8 links",
];

impl PlantModel {
    /// The names `plant.model` takes, in the order the page lists them.
    /// The n-link arm of N links is `nlink_arm_N`, at index N.
    pub const NAMES: [&'static str; 9] = [
        "two_link_arm",
        "vessel",
        "nlink_arm_2",
        "nlink_arm_3",
        "nlink_arm_4",
        "nlink_arm_5",
        "nlink_arm_6",
        "nlink_arm_7",
        "nlink_arm_8",
    ];

    /// The name of this plant in files and URLs.
    pub fn name(&self) -> &'static str {
        match self {
            PlantModel::TwoLinkArm(_) => Self::NAMES[0],
            PlantModel::Vessel(_) => Self::NAMES[1],
            PlantModel::NLinkArm(p) => Self::NAMES[p.links],
        }
    }

    /// The plant called `name` with its default parameters.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "two_link_arm" => Some(PlantModel::TwoLinkArm(TwoLinkArm::default())),
            "vessel" => Some(PlantModel::Vessel(Vessel::default())),
            _ => {
                let links =
                    Self::NAMES[nlink::MIN_LINKS..].iter().position(|&n| n == name)? + nlink::MIN_LINKS;
                Some(PlantModel::NLinkArm(NLinkArm::uniform(links)))
            }
        }
    }

    /// Reads the plant from its JSON object, naming the field of any error as
    /// `plant.<key>`.
    pub(super) fn from_tree(tree: serde_json::Value) -> Result<Self, ScenarioError> {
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
        match Self::from_name(&model) {
            Some(PlantModel::TwoLinkArm(_)) => Ok(PlantModel::TwoLinkArm(read_plant(body)?)),
            Some(PlantModel::Vessel(_)) => Ok(PlantModel::Vessel(read_plant(body)?)),
            Some(PlantModel::NLinkArm(default)) => Ok(PlantModel::NLinkArm(NLinkArm {
                links: default.links,
                ..read_plant(body)?
            })),
            None => Err(parse(
                "plant.model",
                format!(
                    "unknown plant {model:?}; choose one of {}",
                    Self::NAMES.join(", ")
                ),
            )),
        }
    }

    /// Hands the plant to `visitor` as the type it is, with its N; an error when
    /// this build has no simulation compiled for it (the n-link arm without the
    /// `nlink` feature).
    pub fn accept<V: PlantVisitor>(&self, visitor: V) -> Result<V::Output, ScenarioError> {
        match self {
            PlantModel::TwoLinkArm(p) => Ok(visitor.visit::<{ two_link::DOF }, _>(p)),
            PlantModel::Vessel(p) => Ok(visitor.visit::<{ vessel::DOF }, _>(p)),
            PlantModel::NLinkArm(p) => accept_chain(p, visitor),
        }
    }

    /// The plant in words, for the page's selector.
    pub fn label(&self) -> &'static str {
        match self {
            PlantModel::TwoLinkArm(_) => "Two-link arm (the paper's)",
            PlantModel::Vessel(_) => "Surface vessel (CyberShip II)",
            PlantModel::NLinkArm(p) => NLINK_LABELS[p.links - nlink::MIN_LINKS],
        }
    }

    /// How its degrees of freedom are named.
    pub fn dof_names(&self) -> &'static [crate::catalog::Dof] {
        match self {
            PlantModel::TwoLinkArm(_) => &two_link::DOFS,
            PlantModel::Vessel(_) => &vessel::DOFS,
            PlantModel::NLinkArm(p) => &nlink::DOFS[..p.links],
        }
    }

    /// How the page's animation draws the plant: a chain of links from its base
    /// (`arm`, with each link's length) or a hull on its path seen from above
    /// (`vessel`, with the path's reach north and east).
    pub fn view(&self) -> PlantView {
        match self {
            PlantModel::TwoLinkArm(p) => PlantView::Arm {
                links: vec![p.big_l1, p.big_l2],
            },
            PlantModel::Vessel(p) => {
                let (north, east) = p.path_extent();
                PlantView::Vessel { north, east }
            }
            PlantModel::NLinkArm(p) => PlantView::Arm {
                links: p.length.clone(),
            },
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
            PlantModel::NLinkArm(p) => p.links,
        }
    }

    /// Whether this build has the plant's simulation ([`PlantModel::accept`]).
    pub fn simulated(&self) -> bool {
        !matches!(self, PlantModel::NLinkArm(_)) || cfg!(feature = "nlink")
    }

    /// The desired position q_d(0) of the plant's reference at t = 0.
    pub fn reference_start(&self) -> Vec<f64> {
        match self {
            PlantModel::TwoLinkArm(_) => two_link::reference(0.0).q.as_slice().to_vec(),
            PlantModel::Vessel(p) => Plant::<{ vessel::DOF }>::reference(p, 0.0).q.as_slice().to_vec(),
            PlantModel::NLinkArm(p) => NLinkArm::reference_start(p.links),
        }
    }
}

/// The n-link arm handed to the simulation compiled for its number of links.
#[cfg(feature = "nlink")]
fn accept_chain<V: PlantVisitor>(p: &NLinkArm, visitor: V) -> Result<V::Output, ScenarioError> {
    Ok(match p.links {
        2 => visitor.visit::<2, _>(p),
        3 => visitor.visit::<3, _>(p),
        4 => visitor.visit::<4, _>(p),
        5 => visitor.visit::<5, _>(p),
        6 => visitor.visit::<6, _>(p),
        7 => visitor.visit::<7, _>(p),
        8 => visitor.visit::<8, _>(p),
        n => {
            return Err(ScenarioError::Invalid {
                field: "plant.model".into(),
                value: format!("an arm of {n} links"),
                allowed: format!("from {} to {} links", nlink::MIN_LINKS, nlink::MAX_LINKS),
            })
        }
    })
}

/// Without the `nlink` feature (the page's first-screen and explorer modules) the
/// n-link arm has no simulation: the page runs it with the n-link module.
#[cfg(not(feature = "nlink"))]
fn accept_chain<V: PlantVisitor>(p: &NLinkArm, _visitor: V) -> Result<V::Output, ScenarioError> {
    Err(ScenarioError::Invalid {
        field: "plant.model".into(),
        value: PlantModel::NAMES[p.links].into(),
        allowed: "is simulated by the page's n-link module, which it loads when the plant is chosen (this module has no n-link arm simulation)".into(),
    })
}

impl Serialize for PlantModel {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Tagged<'a, T> {
            model: &'static str,
            #[serde(flatten)]
            body: &'a T,
        }
        let model = self.name();
        match self {
            PlantModel::TwoLinkArm(body) => Tagged { model, body }.serialize(serializer),
            PlantModel::Vessel(body) => Tagged { model, body }.serialize(serializer),
            PlantModel::NLinkArm(body) => Tagged { model, body }.serialize(serializer),
        }
    }
}

impl<'de> Deserialize<'de> for PlantModel {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let tree = serde_json::Value::deserialize(deserializer)?;
        PlantModel::from_tree(tree).map_err(serde::de::Error::custom)
    }
}

/// What the page's animation needs of a plant to draw it.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PlantView {
    /// A chain of links from a fixed base, each link's length in m.
    Arm { links: Vec<f64> },
    /// A hull on a path seen from above, with how far the path reaches from its
    /// centre north (x) and east (y), in m.
    Vessel { north: f64, east: f64 },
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
