//! What the live loop drives: the controller alone (the kinematic world: the robot follows the
//! controller exactly) or the controller in the Rapier world ([`Simulation`]). A real robot
//! interface would be one more variant.

use std::borrow::Cow;

use nalgebra::Vector2;
use sim_rapier::Scene;

use crate::command::Command;
use crate::config::Config;
use crate::controller::{Controller, State};
use crate::log::SimSample;
use crate::sim::{Simulation, SimulationSettings};

use super::LiveError;

/// Which world `headsteer live` runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WorldKind {
    /// The robot follows the controller exactly.
    Kinematic,
    /// The controller drives the Rapier world (an empty scene).
    Rapier,
}

impl WorldKind {
    /// `kinematic` or `rapier` (the name in logs and reports).
    pub fn name(self) -> &'static str {
        match self {
            WorldKind::Kinematic => "kinematic",
            WorldKind::Rapier => "rapier",
        }
    }
}

/// The controller and the world it drives.
#[derive(Debug)]
pub enum LiveWorld {
    /// The kinematic world.
    Kinematic(Box<Controller>),
    /// The Rapier world.
    Rapier(Box<Simulation>),
}

impl LiveWorld {
    /// The robot of `config` standing in half-sitting in the `kind` world.
    pub fn new(kind: WorldKind, config: Config) -> Result<LiveWorld, LiveError> {
        Ok(match kind {
            WorldKind::Kinematic => LiveWorld::Kinematic(Box::new(Controller::new(config)?)),
            WorldKind::Rapier => {
                let settings = SimulationSettings::for_config(&config)?;
                LiveWorld::Rapier(Box::new(Simulation::new(config, settings, &Scene::empty())?))
            }
        })
    }

    /// Which world.
    pub fn kind(&self) -> WorldKind {
        match self {
            LiveWorld::Kinematic(_) => WorldKind::Kinematic,
            LiveWorld::Rapier(_) => WorldKind::Rapier,
        }
    }

    /// One control tick on `command` (already validated by the guard).
    pub fn tick(&mut self, command: &Command) -> Result<(), LiveError> {
        match self {
            LiveWorld::Kinematic(c) => {
                c.tick(command);
            }
            LiveWorld::Rapier(s) => {
                s.tick(command)?;
            }
        }
        Ok(())
    }

    /// The controller.
    pub fn controller(&self) -> &Controller {
        match self {
            LiveWorld::Kinematic(c) => c,
            LiveWorld::Rapier(s) => s.controller(),
        }
    }

    /// The measured combined centre of pressure, if the world measures one.
    pub fn cop(&self) -> Option<Vector2<f64>> {
        match self {
            LiveWorld::Kinematic(_) => None,
            LiveWorld::Rapier(s) => s.observation().cop,
        }
    }

    /// Whether the robot has fallen (only the Rapier world can fall).
    pub fn fell(&self) -> bool {
        match self {
            LiveWorld::Kinematic(_) => false,
            LiveWorld::Rapier(s) => s.observation().fell,
        }
    }

    /// What the world measured in the last tick, for the log (`None`: kinematic world).
    pub fn sim_sample(&self) -> Option<SimSample> {
        match self {
            LiveWorld::Kinematic(_) => None,
            LiveWorld::Rapier(s) => Some(s.sim_sample()),
        }
    }

    /// The state to publish: the controller's; in the Rapier world with the measured base
    /// pose, centre of mass and soles in place of the plan (what a real robot's sensors give).
    pub fn published_state(&self) -> Cow<'_, State> {
        match self {
            LiveWorld::Kinematic(c) => Cow::Borrowed(c.state()),
            LiveWorld::Rapier(s) => Cow::Owned(s.measured_state()),
        }
    }
}
