//! The JS boundary: the only module with `#[wasm_bindgen]`, split by concern —
//! [`catalog`] (the names, fields, presets and limits the page shows), [`run`] (one
//! scheme's run, streamed), `rates` (rate studies), [`charts`] (the runs the page
//! draws, reads and exports), `ensemble`, `members`, `map` and `claims` (the
//! explorer's work) and `lesson` (a lesson read, its checks and questions judged:
//! the page loads the explorer's module for it in lesson mode only).
//! Scenarios come in as JS objects of the CLI's JSON shape; runs go out as status,
//! metrics and traces copied into owned `Float64Array`s; charts go out as SVG text
//! drawn by the same chart functions the CLI uses. Every failure reaches JS as an
//! `Error` carrying the Rust message and, for a scenario's, a `field` property with
//! the field's dotted path.
//!
//! The page's first screen loads a module built without the `explorer` feature:
//! it leaves out the rate study (`rates`), the map (`map`, `mapAxes`), the
//! ensembles (`ensemble`, `members`), the claims (`claims`) and the lessons
//! (`lesson`, about 59 KB gzipped of reading and judging), and with them
//! the code only they reach (sweeps, perturbation draws, the band reducer, the
//! heat map and rate charts, the claims' plan and predicates);
//! the explorer's panels and workers load the module built with it when first
//! opened, and the charts draw an ensemble's bands as it gives them.

use js_sys::{Reflect, JSON};
use serde::Serialize;
use wasm_bindgen::prelude::*;

use crate::plot;
use crate::scenario::{Scenario, ScenarioError};
use crate::scheme::Scheme;

mod catalog;
mod charts;
#[cfg(feature = "explorer")]
mod claims;
#[cfg(feature = "explorer")]
mod ensemble;
#[cfg(feature = "explorer")]
mod lesson;
#[cfg(feature = "explorer")]
mod map;
#[cfg(feature = "explorer")]
mod members;
#[cfg(feature = "explorer")]
mod rates;
mod run;

#[cfg(feature = "explorer")]
pub use catalog::map_axes;
pub use catalog::{
    default_scenario, fields, forms, plants, presets, schemes, validate_scenario, MAX_SEED, PAGE_MEMBERS,
};
pub use charts::{Chart, Charts};
#[cfg(feature = "explorer")]
pub use claims::{claim_seeds, ClaimPlan};
#[cfg(feature = "explorer")]
pub use ensemble::EnsembleRuns;
#[cfg(feature = "explorer")]
pub use lesson::LessonPlan;
#[cfg(feature = "explorer")]
pub use map::{MapCells, MapJob};
#[cfg(feature = "explorer")]
pub use members::EnsembleMembers;
#[cfg(feature = "explorer")]
pub use rates::{rate_report, rate_study};
pub use run::{run_scheme, RunResult};

/// Installs the panic hook, once, when the module starts.
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsError> {
    let serializer = serde_wasm_bindgen::Serializer::json_compatible();
    value
        .serialize(&serializer)
        .map_err(|e| JsError::new(&e.to_string()))
}

/// A JS `Error` whose `field` property names the scenario field it is about, so
/// that the page never has to read the field out of the message.
fn field_error(field: &str, message: &str) -> JsValue {
    let error = js_sys::Error::new(message);
    let _ = Reflect::set(&error, &"field".into(), &field.into());
    error.into()
}

fn scenario_error(e: ScenarioError) -> JsValue {
    // Line and column point into a JSON text the caller never saw.
    let message = e.to_string();
    field_error(e.field(), message.split(" at line ").next().unwrap_or(&message))
}

/// Reads and validates a scenario from a JS object; omitted fields keep defaults.
///
/// The object goes through `JSON.stringify` and then the same parser as the CLI's
/// config files, so unknown keys, arrays of the wrong length and non-numbers are
/// refused with the field named, exactly as in a file (NaN and ±Infinity become
/// null there and are refused as "invalid type: null"). A getter that throws or a
/// cyclic object is refused as unreadable. The text read last is not read again.
fn read_scenario(value: JsValue) -> Result<Scenario, JsValue> {
    if value.is_undefined() || value.is_null() {
        return Ok(Scenario::default());
    }
    let text = JSON::stringify(&value)
        .map_err(|e| {
            let why = Reflect::get(&e, &"message".into())
                .ok()
                .and_then(|m| m.as_string())
                .unwrap_or_default();
            field_error(
                "scenario",
                &format!("scenario: the object cannot be read as JSON: {why}"),
            )
        })?
        .as_string()
        .ok_or_else(|| field_error("scenario", "scenario: expected an object"))?;
    LAST_READ.with_borrow_mut(|last| match last {
        Some((read, scenario)) if *read == text => Ok(scenario.clone()),
        _ => {
            let scenario = Scenario::from_json(&text).map_err(scenario_error)?;
            *last = Some((text, scenario.clone()));
            Ok(scenario)
        }
    })
}

thread_local! {
    /// The last scenario text read and what it reads as: an edit is validated once,
    /// though the page's model checks it and its charts then take it (a scenario is
    /// a pure function of its text).
    static LAST_READ: std::cell::RefCell<Option<(String, Scenario)>> = const { std::cell::RefCell::new(None) };
}

fn read_scheme(name: &str) -> Result<Scheme, JsError> {
    Scheme::from_name(name).ok_or_else(|| {
        JsError::new(&format!(
            "scheme: unknown scheme {name:?}; choose from {}",
            Scheme::names()
        ))
    })
}

/// The chart colours called `name`: light when None.
fn read_theme(name: Option<&str>) -> Result<plot::Theme, JsError> {
    match name {
        None => Ok(plot::Theme::LIGHT),
        Some(name) => plot::Theme::from_name(name)
            .ok_or_else(|| JsError::new(&format!("theme: unknown theme {name:?}; choose light or dark"))),
    }
}

fn hex(scheme: Scheme) -> String {
    let c = plot::color(scheme);
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// A JS `Error` about part `part` of an ensemble or a map definition.
#[cfg(feature = "explorer")]
fn part_error(part: &str, message: &str) -> JsValue {
    field_error(part, &format!("{part}: {message}"))
}
