//! [`Trajectory`]: a measured run as columns for numpy, an [`Observer`].

use controller::{Observer, ObserverError, Tick};
use nalgebra::Vector2;
use stepper::Phase;
use zmp_preview::Foot;

/// What a measured run recorded ([`crate::Simulation::run`]), one row per control tick, as flat row-major columns
/// ready for numpy (`shape` in the field docs; `n` ticks, `nq` controller joints, in the
/// controller's joint order). World frame, SI, radians; NaN where there is nothing to measure.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// Number of ticks `n`.
    pub ticks: usize,
    /// Number of joints `nq`.
    pub joints: usize,
    /// Simulated time at the end of each tick, s; `(n,)`.
    pub time: Vec<f64>,
    /// The 6D command of each tick (x, y, z, roll, pitch, yaw); `(n, 6)`.
    pub command: Vec<f64>,
    /// Joint positions sent to the world (controller plus stabilizer), rad; `(n, nq)`.
    pub q_command: Vec<f64>,
    /// Measured joint positions, rad; `(n, nq)`.
    pub q: Vec<f64>,
    /// Measured base position, m; `(n, 3)`.
    pub base_position: Vec<f64>,
    /// Measured base orientation, unit quaternion `x, y, z, w`; `(n, 4)`.
    pub base_orientation: Vec<f64>,
    /// Centre of mass of the simulated robot, m; `(n, 3)`.
    pub com: Vec<f64>,
    /// The controller's planned centre of mass, m; `(n, 3)`.
    pub com_planned: Vec<f64>,
    /// The controller's ZMP (cart-table model of its CoM motion), m; `(n, 2)`.
    pub zmp_planned: Vec<f64>,
    /// Measured centre of pressure of both feet, m; `(n, 2)`, NaN with no foot down.
    pub cop: Vec<f64>,
    /// Measured centre of pressure of each foot, left then right, m; `(n, 2, 2)`, NaN off
    /// the ground.
    pub cop_feet: Vec<f64>,
    /// Ground reaction force on each foot, left then right, N; `(n, 2, 3)`.
    pub force: Vec<f64>,
    /// Which feet are on the ground, left then right; `(n, 2)`.
    pub contact: Vec<bool>,
    /// Signed distance of the measured CoP inside the support polygon of the feet on the
    /// ground, m (negative outside, `-inf` with no contact); `(n,)`.
    pub cop_margin: Vec<f64>,
    /// The target prop is in the head camera's view (false without a target); `(n,)`.
    pub visible: Vec<bool>,
    /// The world has detected a fall (at this tick or before); `(n,)`.
    pub fell: Vec<bool>,
    /// Steps executed so far; `(n,)`.
    pub steps: Vec<usize>,
    /// The stepping phase; `(n,)`.
    pub phase: Vec<Phase>,
}

impl Trajectory {
    /// An empty trajectory of a robot with `nq` joints, with room for `n` ticks.
    pub fn with_capacity(nq: usize, n: usize) -> Trajectory {
        Trajectory {
            ticks: 0,
            joints: nq,
            time: Vec::with_capacity(n),
            command: Vec::with_capacity(6 * n),
            q_command: Vec::with_capacity(nq * n),
            q: Vec::with_capacity(nq * n),
            base_position: Vec::with_capacity(3 * n),
            base_orientation: Vec::with_capacity(4 * n),
            com: Vec::with_capacity(3 * n),
            com_planned: Vec::with_capacity(3 * n),
            zmp_planned: Vec::with_capacity(2 * n),
            cop: Vec::with_capacity(2 * n),
            cop_feet: Vec::with_capacity(4 * n),
            force: Vec::with_capacity(6 * n),
            contact: Vec::with_capacity(2 * n),
            cop_margin: Vec::with_capacity(n),
            visible: Vec::with_capacity(n),
            fell: Vec::with_capacity(n),
            steps: Vec::with_capacity(n),
            phase: Vec::with_capacity(n),
        }
    }

    /// Appends one tick of a measured run (a tick without an observation is skipped: the
    /// columns stay aligned).
    pub fn push(&mut self, tick: &Tick<'_>) {
        let Some(o) = tick.observation else { return };
        let s = tick.state;
        let xy = |p: Option<Vector2<f64>>| p.map_or([f64::NAN; 2], |p| [p.x, p.y]);
        self.ticks += 1;
        self.time.push(o.time);
        self.command.extend_from_slice(&tick.command.axes);
        self.q_command.extend_from_slice(tick.q_command);
        self.q.extend_from_slice(&o.q);
        self.base_position.extend_from_slice(o.base.translation.vector.as_slice());
        self.base_orientation.extend_from_slice(o.base.rotation.coords.as_slice());
        self.com.extend_from_slice(o.com.as_slice());
        self.com_planned.extend_from_slice(s.com.as_slice());
        self.zmp_planned.extend_from_slice(s.zmp.as_slice());
        self.cop.extend_from_slice(&xy(o.cop));
        for f in Foot::ALL {
            self.cop_feet.extend_from_slice(&xy(o.cop_feet[f]));
            self.force.extend_from_slice(o.force[f].as_slice());
        }
        self.contact.extend_from_slice(&o.contact);
        self.cop_margin.push(o.cop_margin);
        self.visible.push(o.visible.unwrap_or(false));
        self.fell.push(o.fell());
        self.steps.push(s.steps);
        self.phase.push(s.phase);
    }
}

impl Observer for Trajectory {
    fn observe(&mut self, tick: &Tick<'_>) -> Result<(), ObserverError> {
        self.push(tick);
        Ok(())
    }
}
