//! The typed events of a tick agree with what the states and the controller's footstep lists
//! say happened (a second route to the same facts), and a tick with nothing to say has none.

use controller::{
    Command, CommandError, Config, Controller, Event, Kinematic, Observer, ObserverError, Runner,
    Scenario, Tick,
};
use stepper::{Phase, PlanKind};

/// Everything the events said, and what the states say, over a run.
#[derive(Default)]
struct Tally {
    phase_changes: Vec<(Phase, Phase)>,
    state_changes: Vec<(Phase, Phase)>,
    last_phase: Option<Phase>,
    planned: Vec<zmp_preview::Footstep>,
    touchdowns: Vec<(usize, zmp_preview::Footstep)>,
    triggers: usize,
    head_stops: usize,
    straightened: usize,
    refused: Vec<CommandError>,
    failures: usize,
    quiet_ticks: usize,
}

impl Observer for Tally {
    fn observe(&mut self, tick: &Tick<'_>) -> Result<(), ObserverError> {
        let s = tick.state;
        if let Some(p) = self.last_phase
            && p != s.phase
        {
            self.state_changes.push((p, s.phase));
        }
        self.last_phase = Some(s.phase);
        if s.events.is_empty() {
            self.quiet_ticks += 1;
        }
        for (i, e) in s.events.iter().enumerate() {
            match e {
                Event::PhaseChanged { from, to } => {
                    assert_eq!(i, 0, "a phase change comes first");
                    self.phase_changes.push((*from, *to));
                }
                Event::StepTriggered(_) => self.triggers += 1,
                Event::HeadStopped { .. } => self.head_stops += 1,
                Event::Straightened => self.straightened += 1,
                Event::StepPlanned { footsteps, .. } => self.planned.extend_from_slice(footsteps),
                Event::Touchdown { step, footstep } => self.touchdowns.push((*step, *footstep)),
                Event::CommandRefused(why) => self.refused.push(*why),
                Event::Failed(_) => self.failures += 1,
                _ => {}
            }
        }
        Ok(())
    }
}

fn run(scenario: &Scenario, edit: impl Fn(usize, &mut Command)) -> (Tally, Runner<Kinematic>) {
    let config = Config::builtin().unwrap();
    let dt = config.controller.dt;
    let mut runner = Runner::new(Controller::new(config).unwrap(), Kinematic);
    let mut tally = Tally { last_phase: Some(runner.state().phase), ..Tally::default() };
    let commands: Vec<Command> = scenario
        .commands(dt)
        .into_iter()
        .enumerate()
        .map(|(k, mut c)| {
            edit(k, &mut c);
            c
        })
        .collect();
    runner.run(commands, &mut [&mut tally]).unwrap();
    (tally, runner)
}

#[test]
fn the_events_of_a_turn_are_what_the_states_show() {
    let (t, runner) = run(&Scenario::builtin("turn-on-spot").unwrap(), |_, _| {});
    let ctl = runner.controller();
    assert!(t.phase_changes.len() >= 4, "stop, straighten, step, steer: {:?}", t.phase_changes);
    assert_eq!(t.phase_changes, t.state_changes);
    assert_eq!(t.planned, ctl.planned_footsteps());
    let executed = ctl.executed_footsteps();
    assert_eq!(t.touchdowns.len(), executed.len());
    assert_eq!(t.touchdowns.len(), runner.state().steps);
    for (k, (step, f)) in t.touchdowns.iter().enumerate() {
        assert_eq!(*step, k + 1);
        assert_eq!(*f, executed[k]);
    }
    // A rotation is triggered once and then steps on: one stop and one straightening.
    assert!(t.triggers >= 1 && t.head_stops == t.triggers && t.straightened == t.triggers);
    assert!(t.refused.is_empty() && t.failures == 0);
    // Most ticks have nothing to say (and allocate nothing for it).
    assert!(t.quiet_ticks as f64 > 0.9 * runner.state().tick as f64);
}

#[test]
fn a_refused_command_says_why() {
    let scenario = Scenario::builtin("look-under-table").unwrap();
    let (t, runner) = run(&scenario, |k, c| match k {
        10 => c.axes[2] = f64::NAN,
        20 => c.axes[4] = 1.5,
        _ => {}
    });
    assert!(
        matches!(t.refused[..], [
            CommandError::NonFinite { axis: "z", value },
            CommandError::OutOfRange { axis: "pitch", value: 1.5 },
        ] if value.is_nan()),
        "{:?}",
        t.refused
    );
    assert_eq!(t.refused.len(), 2);
    assert_eq!(runner.state().refused_total, 2);
    assert_eq!(t.refused[1].to_string(), "axis pitch = 1.5 is outside [-1, 1]");
}

#[test]
fn a_plan_is_reported_with_its_kind() {
    // Push the head forward until the robot steps: one translation plan of one step.
    let script = "# forward\n0, 0,0,0, 0,0,0\n0.3, 1,0,0, 0,0,0\n6, 1,0,0, 0,0,0\n";
    let scenario = Scenario::parse("forward", script).unwrap();
    let config = Config::builtin().unwrap();
    let mut ctl = Controller::new(config).unwrap();
    let mut kinds = Vec::new();
    for c in scenario.commands(0.005) {
        for e in &ctl.tick(&c).events {
            if let Event::StepPlanned { kind, scale, footsteps } = e {
                kinds.push((*kind, *scale, footsteps.len()));
            }
        }
    }
    assert!(!kinds.is_empty(), "the push should make the robot step");
    assert_eq!(kinds[0], (PlanKind::Translation, 1.0, 1));
}

#[test]
fn events_name_themselves_and_read_as_one_line() {
    let (t, _) = run(&Scenario::builtin("turn-on-spot").unwrap(), |_, _| {});
    let (step, footstep) = t.touchdowns[0];
    let down = Event::Touchdown { step, footstep };
    assert_eq!(down.name(), "touchdown");
    let line = down.to_string();
    assert!(line.starts_with("step 1: ") && line.contains(" foot down at ("), "{line}");
    assert!(!line.contains('\n'));
    let refused = Event::CommandRefused(CommandError::OutOfRange { axis: "yaw", value: 2.0 });
    assert_eq!(refused.name(), "command_refused");
    assert_eq!(refused.to_string(), "command refused: axis yaw = 2 is outside [-1, 1]");
    let plan =
        Event::StepPlanned { kind: PlanKind::Rotation, scale: 1.0, footsteps: vec![footstep] };
    assert_eq!(plan.to_string(), "rotation plan: 1 step, scale 1.00");
    let change = Event::PhaseChanged { from: Phase::Steering, to: Phase::Stopping };
    assert_eq!(change.to_string(), "phase steering -> stopping");
}
