//! The one loop: every control tick the [`Runner`] ticks the controller on a command, puts the
//! stabilizer's offsets on its joint positions (a measured plant only), steps the [`Plant`],
//! and hands the tick to [`Observer`]s (pass marks, logs, live publishers, trajectories).
//!
//! The runner reads no clock: a live loop keeps its clock outside and calls
//! [`Runner::tick`] on its deadlines.

use zmp_preview::{Feet, Foot, Footstep, SupportPhase};

use crate::command::Command;
use crate::controller::Controller;
use crate::error::ControllerError;
use crate::marks::{LANDING_ERROR_M, SUPPORT_SLIP_M, landing_error, support_slip};
use crate::operator::Operator;
use crate::plant::{Observation, Plant};
use crate::recorder::{Recorder, Summary};
use crate::scenario::Scenario;
use crate::stabilizer::{FootReading, Stabilizer, StabilizerSettings};
use crate::state::{State, StepFailure};

/// One tick as observers see it (after the tick; the start has `state.tick == 0`).
#[derive(Debug, Clone, Copy)]
pub struct Tick<'a> {
    /// The world's name (`kinematic`, `rapier`).
    pub world: &'static str,
    /// The command as given, before any refusal (zero at the start).
    pub command: &'a Command,
    /// The controller's state after the tick.
    pub state: &'a State,
    /// Every footstep planned so far, in order.
    pub planned: &'a [Footstep],
    /// How many of them have been executed.
    pub executed: usize,
    /// The joint positions sent to the plant (controller plus stabilizer), controller order.
    pub q_command: &'a [f64],
    /// What the plant measured; `None` in a plant that measures nothing.
    pub observation: Option<&'a Observation>,
}

/// An observer's failure (writing a file, a closed channel), with its cause.
#[derive(Debug, thiserror::Error)]
#[error(transparent)]
pub struct ObserverError(Box<dyn std::error::Error + Send + Sync + 'static>);

impl ObserverError {
    /// An observer error from its cause.
    pub fn new(cause: impl std::error::Error + Send + Sync + 'static) -> ObserverError {
        ObserverError(Box::new(cause))
    }

    /// The cause, if it is an `E`.
    pub fn downcast_ref<E: std::error::Error + 'static>(&self) -> Option<&E> {
        self.0.downcast_ref()
    }
}

/// Something that watches a run tick by tick.
pub trait Observer {
    /// Takes one tick.
    fn observe(&mut self, tick: &Tick<'_>) -> Result<(), ObserverError>;
}

/// An observer from a closure (progress bars, ad-hoc checks).
pub struct FnObserver<F>(pub F);

impl<F: FnMut(&Tick<'_>)> Observer for FnObserver<F> {
    fn observe(&mut self, tick: &Tick<'_>) -> Result<(), ObserverError> {
        (self.0)(tick);
        Ok(())
    }
}

/// Why a run stopped early.
#[derive(Debug, thiserror::Error)]
pub enum RunError<E: std::error::Error + 'static> {
    /// The plant failed.
    #[error(transparent)]
    Plant(E),
    /// An observer failed.
    #[error(transparent)]
    Observer(#[from] ObserverError),
}

/// The controller, the stabilizer and the plant they drive. Deterministic: the same config,
/// plant and commands give bit-identical ticks.
#[derive(Debug)]
pub struct Runner<P: Plant> {
    controller: Controller,
    stabilizer: Option<Stabilizer>,
    plant: P,
    command: Command,
    q_command: Vec<f64>,
    measured: Measured,
}

/// What the runner checks the measured robot by, tick to tick: its soles, support and steps
/// at the last observation, and which supporting soles are sliding.
#[derive(Debug, Default)]
struct Measured {
    last: Option<(Feet, SupportPhase, usize)>,
    slipping: [bool; 2],
}

impl<P: Plant> Runner<P> {
    /// `controller` driving `plant`, open loop (no stabilizer).
    pub fn new(controller: Controller, plant: P) -> Runner<P> {
        let q_command = controller.state().q.clone();
        let measured = Measured::default();
        Runner { controller, stabilizer: None, plant, command: Command::ZERO, q_command, measured }
    }

    /// With the [stabilizer](StabilizerSettings) between the controller's joints and the
    /// plant's, fed by the plant's foot force sensors.
    pub fn with_stabilizer(
        mut self,
        settings: StabilizerSettings,
    ) -> Result<Self, ControllerError> {
        self.stabilizer = Some(Stabilizer::new(&self.controller, settings)?);
        Ok(self)
    }

    /// One control tick on `command` (refused by the controller if invalid: the robot keeps
    /// standing). On a plant error the controller has ticked and the plant has not.
    pub fn tick(&mut self, command: &Command) -> Result<Tick<'_>, P::Error> {
        self.command = *command;
        self.controller.tick(command);
        let s = self.controller.state();
        match (&mut self.stabilizer, self.plant.observation()) {
            (Some(stabilizer), Some(o)) => {
                let feet = Foot::ALL.map(|f| FootReading {
                    force: o.force[f].z,
                    cop: o.cop_feet[f],
                    sole: o.soles[f],
                });
                let model = &self.controller.config().robot.model;
                let dq = stabilizer.update(model, s, &feet);
                for ((c, q), d) in self.q_command.iter_mut().zip(&s.q).zip(dq) {
                    *c = q + d;
                }
            }
            _ => self.q_command.copy_from_slice(&s.q),
        }
        self.plant.step(&self.q_command)?;
        self.check_measured();
        Ok(self.view())
    }

    /// The step failures a measured world shows (the pass marks' tolerances): a sole landed
    /// more than 2 cm off its plan relative to the support sole, a supporting sole
    /// moving more than 5 mm in a tick (reported once while it slides). Each is reported to
    /// the controller, which counts it ([`Controller::report_step_failure`]).
    fn check_measured(&mut self) {
        let Some(o) = self.plant.observation() else { return };
        let soles = Feet { left: o.soles[0], right: o.soles[1] };
        let s = self.controller.state();
        let mut failed = Vec::new();
        if let Some((before, was, steps)) = self.measured.last {
            let executed = self.controller.executed_footsteps();
            for step in executed.iter().take(s.steps).skip(steps) {
                let (distance_m, yaw_error_rad) =
                    landing_error(&soles, s.feet.get(step.foot.other()), step);
                if distance_m > LANDING_ERROR_M {
                    failed.push(StepFailure::LandingMissed {
                        foot: step.foot,
                        distance_m,
                        yaw_error_rad,
                    });
                }
            }
            let slip = support_slip(&soles, &before, s.support, was);
            for (k, foot) in Foot::ALL.into_iter().enumerate() {
                let sliding = slip[k] > SUPPORT_SLIP_M;
                if sliding && !self.measured.slipping[k] {
                    failed.push(StepFailure::SupportSlipped { foot, distance_m: slip[k] });
                }
                self.measured.slipping[k] = sliding;
            }
        }
        self.measured.last = Some((soles, s.support, s.steps));
        for f in failed {
            self.controller.report_step_failure(f);
        }
    }

    /// Runs `commands`, one a tick, handing every tick to `observers` in order. Stops at the
    /// first error.
    pub fn run(
        &mut self,
        commands: impl IntoIterator<Item = Command>,
        observers: &mut [&mut dyn Observer],
    ) -> Result<(), RunError<P::Error>> {
        for c in commands {
            self.tick(&c).map_err(RunError::Plant)?;
            let tick = self.view();
            for o in observers.iter_mut() {
                o.observe(&tick)?;
            }
        }
        Ok(())
    }

    /// Runs `scenario` from here, judged by its pass marks ([`Recorder`]), handing every
    /// tick to `observers` too.
    pub fn run_scenario(
        &mut self,
        scenario: &Scenario,
        observers: &mut [&mut dyn Observer],
    ) -> Result<Summary, RunError<P::Error>> {
        let commands = scenario.commands(self.controller.config().controller.dt);
        let mut rec = Recorder::new(&self.view(), self.controller.config(), &scenario.name);
        let mut all: Vec<&mut dyn Observer> = Vec::with_capacity(observers.len() + 1);
        all.push(&mut rec);
        for o in observers.iter_mut() {
            all.push(&mut **o);
        }
        self.run(commands, &mut all)?;
        drop(all);
        Ok(rec.finish())
    }

    /// Runs scenario `name` played by `operator` (its commands from each tick's view) until
    /// its goal is met or `max_time` s have passed, judged by the scenario's pass marks.
    pub fn run_operator(
        &mut self,
        name: &str,
        operator: &mut Operator,
        max_time: f64,
        observers: &mut [&mut dyn Observer],
    ) -> Result<Summary, RunError<P::Error>> {
        let mut rec = Recorder::new(&self.view(), self.controller.config(), name);
        let dt = self.controller.config().controller.dt;
        let ticks = (max_time / dt).ceil() as u64;
        let start = self.state().tick;
        while !operator.done() && self.state().tick - start < ticks {
            let command = operator.command(&self.view());
            self.tick(&command).map_err(RunError::Plant)?;
            let tick = self.view();
            rec.observe(&tick)?;
            for o in observers.iter_mut() {
                o.observe(&tick)?;
            }
        }
        Ok(rec.finish())
    }

    /// The last tick (or the start).
    pub fn view(&self) -> Tick<'_> {
        Tick {
            world: self.plant.world(),
            command: &self.command,
            state: self.controller.state(),
            planned: self.controller.planned_footsteps(),
            executed: self.controller.executed_footsteps().len(),
            q_command: &self.q_command,
            observation: self.plant.observation(),
        }
    }

    /// The controller.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The controller's state after the last tick.
    pub fn state(&self) -> &State {
        self.controller.state()
    }

    /// The plant.
    pub fn plant(&self) -> &P {
        &self.plant
    }

    /// The plant, for disturbances.
    pub fn plant_mut(&mut self) -> &mut P {
        &mut self.plant
    }

    /// The stabilizer, if any.
    pub fn stabilizer(&self) -> Option<&Stabilizer> {
        self.stabilizer.as_ref()
    }

    /// The joint positions sent to the plant at the last tick, controller order, rad.
    pub fn q_command(&self) -> &[f64] {
        &self.q_command
    }

    /// The controller and the plant.
    pub fn into_parts(self) -> (Controller, P) {
        (self.controller, self.plant)
    }
}
