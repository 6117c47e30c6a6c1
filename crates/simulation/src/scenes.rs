//! The preset scenes of the scenarios: the screen and the object of `find-hidden-object`,
//! the table of `look-under-table`.

use std::sync::OnceLock;

use controller::Scenario;
use sim_rapier::{Scene, SceneScale};
use wbik::{Data, Robot};

use crate::plant::SimulationError;

/// What sizes a robot's scenes, in half-sitting: head camera height, the widest link origin
/// from the mid-line (the arms), CoM height (m).
fn measures(robot: &Robot) -> Result<[f64; 3], SimulationError> {
    let model = &robot.model;
    let (base, q) = robot.config.half_sitting(model).map_err(controller::ControllerError::from)?;
    let mut d = Data::new(model);
    model.forward_kinematics(&mut d, &base, &q).map_err(controller::ControllerError::from)?;
    let camera = model
        .frame_id(&robot.config.frames.head_camera)
        .map_err(controller::ControllerError::from)?;
    let wide = d.frame_poses().iter().map(|p| p.translation.y.abs()).fold(0.0, f64::max);
    Ok([d.frame_pose(camera).translation.z, wide, d.com().z])
}

/// How the preset scenes are sized for `robot`: its measures over the built-in hrp2c's, so
/// that the screen stands as far beyond its arms, the object as high against its camera and
/// the table's underside as far between its standing and crouched camera heights (hrp2c's
/// scenes are [`SceneScale::ONE`] exactly).
pub fn scene_scale(robot: &Robot) -> Result<SceneScale, SimulationError> {
    static HRP2C: OnceLock<[f64; 3]> = OnceLock::new();
    let reference = match HRP2C.get() {
        Some(r) => *r,
        None => {
            let hrp2c = wbik::builtin::hrp2c().map_err(controller::ControllerError::from)?;
            *HRP2C.get_or_init(|| measures(&hrp2c).unwrap_or([1.0; 3]))
        }
    };
    let [camera, wide, com] = measures(robot)?;
    Ok(SceneScale {
        forward: com / reference[2],
        lateral: (wide / reference[1]).max(1.0),
        height: camera / reference[0],
    })
}

/// The name of a built-in scenario's preset scene: `find-hidden-object` → `hidden-object`,
/// `look-under-table` → `under-table`, anything else → `empty` (see [`scene_by_name`]).
pub fn scenario_scene_name(scenario: &str) -> &'static str {
    match scenario {
        "find-hidden-object" => "hidden-object",
        "look-under-table" => "under-table",
        _ => "empty",
    }
}

/// The preset scenes by name, sized by `k`.
fn preset_scene(name: &str, k: SceneScale) -> Option<Scene> {
    match name {
        "empty" => Some(Scene::empty()),
        "hidden-object" => Some(Scene::hidden_object_scaled(k)),
        "under-table" => Some(Scene::under_table_scaled(k)),
        _ => None,
    }
}

/// The scene of a built-in scenario sized for `robot` ([`scene_scale`]):
/// `find-hidden-object` → [`Scene::hidden_object`], `look-under-table` →
/// [`Scene::under_table`], anything else → [`Scene::empty`].
pub fn scenario_scene(scenario: &str, robot: &Robot) -> Result<Scene, SimulationError> {
    Ok(preset_scene(scenario_scene_name(scenario), scene_scale(robot)?).unwrap_or_default())
}

/// Checks that `name` is a scene [`scene_by_name`] knows.
pub fn check_scene_name(name: &str) -> Result<(), SimulationError> {
    let known =
        preset_scene(name, SceneScale::ONE).is_some() || Scenario::names().any(|n| n == name);
    if known {
        Ok(())
    } else {
        Err(SimulationError::Settings(format!(
            "unknown scene '{name}' (known: empty, hidden-object, under-table, or a scenario name)"
        )))
    }
}

/// A preset scene by name, sized for `robot`: `empty`, `hidden-object`, `under-table`, or a
/// built-in scenario's name (its scene, see [`scenario_scene`]).
pub fn scene_by_name(name: &str, robot: &Robot) -> Result<Scene, SimulationError> {
    check_scene_name(name)?;
    match preset_scene(name, scene_scale(robot)?) {
        Some(scene) => Ok(scene),
        None => scenario_scene(name, robot),
    }
}
