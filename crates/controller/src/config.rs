//! Everything a controller needs, read from one robot config file: the robot (`wbik`), the
//! stepping rules (`[stepping]`, the `stepper` crate), and the controller's own `[controller]`
//! section, which may be omitted (documented defaults).

use std::path::Path;

use serde::Deserialize;
use stepper::StepperParams;
use wbik::Robot;
use wbik::ik::{IkSettings, StackSettings};
use zmp_preview::{GaitSettings, PreviewSettings};

use crate::error::ControllerError;

/// The controller's own settings (`[controller]` in the robot config). Units SI.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerSettings {
    /// Control period (s); default 0.005 (the paper's 5 ms).
    pub dt: f64,
    /// Head speed at full deflection of a translation axis (m/s); default 0.10.
    pub max_linear_speed: f64,
    /// Head rotation rate at full deflection of a rotation axis (rad/s); default 0.5
    /// (about 29°/s).
    pub max_angular_speed: f64,
    /// Minimum-jerk filter horizon D (s); default 5/6, the ~500 ms input-to-output lag the
    /// paper reports (lag = 0.6·D).
    pub filter_duration: f64,
    /// How far the head target may lead the measured head before it stops integrating (m);
    /// default 0.02. Keeps the target from winding up when the body cannot follow.
    pub leash_linear: f64,
    /// The same for orientation (rad); default 0.1.
    pub leash_angular: f64,
    /// Single-support duration of a step (s); default 0.8 (zmp_preview's default).
    pub single_support: f64,
    /// Double-support duration between steps (s); default 0.1.
    pub double_support: f64,
    /// Swing-foot lift (m); default 0.05.
    pub step_height: f64,
}

impl Default for ControllerSettings {
    fn default() -> Self {
        ControllerSettings {
            dt: 0.005,
            max_linear_speed: 0.10,
            max_angular_speed: 0.5,
            filter_duration: 5.0 / 6.0,
            leash_linear: 0.02,
            leash_angular: 0.1,
            single_support: 0.8,
            double_support: 0.1,
            step_height: 0.05,
        }
    }
}

impl ControllerSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> ControllerSettingsBuilder {
        ControllerSettingsBuilder { settings: ControllerSettings::default() }
    }

    /// Checks every field: all positive and finite; head speeds a head can have (at most
    /// 2 m/s and 5 rad/s).
    pub fn validate(&self) -> Result<(), ControllerError> {
        let positive = [
            ("dt", self.dt),
            ("max_linear_speed", self.max_linear_speed),
            ("max_angular_speed", self.max_angular_speed),
            ("filter_duration", self.filter_duration),
            ("leash_linear", self.leash_linear),
            ("leash_angular", self.leash_angular),
            ("single_support", self.single_support),
            ("double_support", self.double_support),
            ("step_height", self.step_height),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(ControllerError::Config(format!(
                    "controller.{name} must be a positive number, got {v}"
                )));
            }
        }
        if self.max_linear_speed > 2.0 || self.max_angular_speed > 5.0 {
            return Err(ControllerError::Config(
                "controller speeds above 2 m/s or 5 rad/s are not a head's".into(),
            ));
        }
        Ok(())
    }
}

/// Builds [`ControllerSettings`]; [`ControllerSettingsBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct ControllerSettingsBuilder {
    settings: ControllerSettings,
}

impl ControllerSettingsBuilder {
    /// Sets [`ControllerSettings::dt`] (s).
    pub fn dt(mut self, dt: f64) -> Self {
        self.settings.dt = dt;
        self
    }
    /// Sets [`ControllerSettings::max_linear_speed`] (m/s).
    pub fn max_linear_speed(mut self, v: f64) -> Self {
        self.settings.max_linear_speed = v;
        self
    }
    /// Sets [`ControllerSettings::max_angular_speed`] (rad/s).
    pub fn max_angular_speed(mut self, w: f64) -> Self {
        self.settings.max_angular_speed = w;
        self
    }
    /// Sets [`ControllerSettings::filter_duration`] (s).
    pub fn filter_duration(mut self, d: f64) -> Self {
        self.settings.filter_duration = d;
        self
    }
    /// Sets [`ControllerSettings::leash_linear`] (m) and [`ControllerSettings::leash_angular`]
    /// (rad).
    pub fn leash(mut self, linear: f64, angular: f64) -> Self {
        self.settings.leash_linear = linear;
        self.settings.leash_angular = angular;
        self
    }
    /// Sets [`ControllerSettings::single_support`] and [`ControllerSettings::double_support`]
    /// (s).
    pub fn support_durations(mut self, single: f64, double: f64) -> Self {
        self.settings.single_support = single;
        self.settings.double_support = double;
        self
    }
    /// Sets [`ControllerSettings::step_height`] (m).
    pub fn step_height(mut self, h: f64) -> Self {
        self.settings.step_height = h;
        self
    }
    /// The settings, validated.
    pub fn build(self) -> Result<ControllerSettings, ControllerError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}

/// A section's error, said to be in the config file `path`.
fn in_file(e: ControllerError, path: &Path) -> ControllerError {
    ControllerError::InFile { path: path.to_path_buf(), error: Box::new(e) }
}

#[derive(Deserialize, Default)]
struct Sections {
    #[serde(default)]
    controller: Option<ControllerSettings>,
}

/// A complete controller configuration.
#[derive(Debug, Clone)]
pub struct Config {
    /// The robot: model, frames, half-sitting, URDF text.
    pub robot: Robot,
    /// Stepping rules.
    pub stepping: StepperParams,
    /// Controller settings.
    pub controller: ControllerSettings,
    /// IK settings.
    pub ik: IkSettings,
    /// Gains of the paper's IK stack.
    pub stack: StackSettings,
}

impl Config {
    /// The built-in HRP-2-class robot with its config.
    pub fn builtin() -> Result<Config, ControllerError> {
        Config::from_robot(wbik::builtin::hrp2c()?)
    }

    /// A robot from its config file (the URDF path is read from it).
    pub fn load(config_path: impl AsRef<Path>) -> Result<Config, ControllerError> {
        let path = config_path.as_ref();
        Config::from_robot(Robot::load(path)?).map_err(|e| in_file(e, path))
    }

    /// A robot from a URDF file and a config file.
    pub fn load_with_urdf(
        urdf: impl AsRef<Path>,
        config: impl AsRef<Path>,
    ) -> Result<Config, ControllerError> {
        let path = config.as_ref();
        Config::from_robot(Robot::load_with_urdf(urdf, path)?).map_err(|e| in_file(e, path))
    }

    /// Completes a loaded robot with the sections of its config text.
    pub fn from_robot(robot: Robot) -> Result<Config, ControllerError> {
        let text = &robot.config.source;
        let stepping = StepperParams::from_toml_str(text)?;
        crate::fit::check_stepping(&robot, &stepping, text)?;
        let sections: Sections = toml::from_str(text)
            .map_err(|e| ControllerError::Config(wbik::toml_message(&e, text)))?;
        let controller = sections.controller.unwrap_or_default();
        controller.validate()?;
        let ik = IkSettings::builder().dt(controller.dt).build()?;
        Ok(Config { robot, stepping, controller, ik, stack: StackSettings::default() })
    }

    /// The walking-pattern settings implied by the robot and controller.
    pub fn gait(&self) -> Result<GaitSettings, ControllerError> {
        let f = self.robot.config.feet;
        Ok(GaitSettings::builder()
            .single_support(self.controller.single_support)
            .double_support(self.controller.double_support)
            .step_height(self.controller.step_height)
            .sole_length(f.length)
            .sole_width(f.width)
            .build()?)
    }

    /// Preview-control settings for a CoM height (m).
    pub fn preview(&self, com_height: f64) -> Result<PreviewSettings, ControllerError> {
        Ok(PreviewSettings::builder().dt(self.controller.dt).com_height(com_height).build()?)
    }
}
