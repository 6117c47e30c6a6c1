//! The preset scenes of the scenarios: the screen and the object of `find-hidden-object`,
//! the table of `look-under-table`.

use controller::Scenario;
use sim_rapier::Scene;

use crate::plant::SimulationError;

/// The name of a built-in scenario's preset scene: `find-hidden-object` → `hidden-object`,
/// `look-under-table` → `under-table`, anything else → `empty` (see [`scene_by_name`]).
pub fn scenario_scene_name(scenario: &str) -> &'static str {
    match scenario {
        "find-hidden-object" => "hidden-object",
        "look-under-table" => "under-table",
        _ => "empty",
    }
}

/// The preset scenes by name.
fn preset_scene(name: &str) -> Option<Scene> {
    match name {
        "empty" => Some(Scene::empty()),
        "hidden-object" => Some(Scene::hidden_object()),
        "under-table" => Some(Scene::under_table()),
        _ => None,
    }
}

/// The scene of a built-in scenario: `find-hidden-object` → [`Scene::hidden_object`],
/// `look-under-table` → [`Scene::under_table`], anything else → [`Scene::empty`].
pub fn scenario_scene(scenario: &str) -> Scene {
    preset_scene(scenario_scene_name(scenario)).unwrap_or_default()
}

/// A preset scene by name: `empty`, `hidden-object`, `under-table`, or a built-in scenario's
/// name (its scene, see [`scenario_scene`]).
pub fn scene_by_name(name: &str) -> Result<Scene, SimulationError> {
    match preset_scene(name) {
        Some(scene) => Ok(scene),
        None if Scenario::names().any(|n| n == name) => Ok(scenario_scene(name)),
        None => Err(SimulationError::Settings(format!(
            "unknown scene '{name}' (known: empty, hidden-object, under-table, or a scenario name)"
        ))),
    }
}
