//! The list of plants a scenario can simulate (`plant.model`): each one's name,
//! label, degrees of freedom, how the page's animation draws it, and the handing
//! of it to the simulation compiled for its N.

use serde::{Deserialize, Serialize};

use super::ScenarioError;
use crate::model::vessel::Vessel;
use crate::model::{two_link, vessel, PlantVisitor, TwoLinkArm};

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
