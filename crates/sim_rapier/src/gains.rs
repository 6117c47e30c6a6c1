//! PD gains derived from the robot, for joints that no gain rule names.
//!
//! A position motor must hold what its joint carries. For joint `j` with unit axis `a`
//! through `p` (the robot in its initial pose), and a set `X` of bodies it moves:
//! - the inertia about the axis, `I = Σ aᵀ R Iᵦ Rᵀ a + m |r⊥|²` (r from `p` to a body's CoM);
//! - the gravity torque about the axis, `τ = |a · Σ (c − p) × m g|`.
//!
//! `X` is the joint's subtree (the links beyond it, away from the base). A joint between the
//! base and a foot also carries, when that foot is the support, everything else: for those
//! the larger of the two sets is taken. Then
//!
//! `k = max(I ω², τ / sag)`, `d = 2 ζ √(k I)`,
//!
//! so the joint's closed loop rings no slower than `ω` and sags under gravity no more than
//! `sag`. The constants ([`DerivedGains::default`]) were set on hrp2c, whose hand-tuned gains
//! (20000/300 legs, 300/5 arms, STACK.md) stood 200 soak sessions: its knees get 17–21 kN·m/rad.

use nalgebra::{Isometry3, Vector3};
use rapier3d::dynamics::JointAxis;

use crate::robot::RobotDesc;
use crate::settings::Gains;

/// The rule's constants. Defaults: `frequency` 6 Hz, `max_sag` 0.25°, `damping_ratio` 0.5,
/// `min_stiffness` 20 N·m/rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DerivedGains {
    /// Natural frequency of a joint's loop with what it carries, Hz.
    pub frequency: f64,
    /// Largest static deflection under gravity, rad.
    pub max_sag: f64,
    /// Damping ratio ζ.
    pub damping_ratio: f64,
    /// Floor of the stiffness (fingers, a light head), N·m/rad (N/m for prismatic joints).
    pub min_stiffness: f64,
}

impl Default for DerivedGains {
    fn default() -> DerivedGains {
        DerivedGains {
            frequency: 6.0,
            max_sag: 0.25f64.to_radians(),
            damping_ratio: 0.5,
            min_stiffness: 20.0,
        }
    }
}

impl DerivedGains {
    /// Checks the constants (finite, positive).
    pub fn is_valid(&self) -> bool {
        [self.frequency, self.max_sag, self.damping_ratio, self.min_stiffness]
            .iter()
            .all(|v| v.is_finite() && *v > 0.0)
    }

    /// The gains of one joint carrying inertia `inertia` (kg·m², or kg for a prismatic
    /// joint) and gravity load `load` (N·m, or N).
    pub fn gains(&self, inertia: f64, load: f64) -> Gains {
        let w = 2.0 * std::f64::consts::PI * self.frequency;
        let k = (inertia * w * w).max(load / self.max_sag).max(self.min_stiffness);
        let d = 2.0 * self.damping_ratio * (k * inertia.max(1e-6)).sqrt();
        Gains::new(k, d)
    }
}

/// What joint `j` carries: (inertia about or mass along its axis, gravity torque or force).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLoad {
    /// kg·m² (revolute) or kg (prismatic).
    pub inertia: f64,
    /// N·m (revolute) or N (prismatic).
    pub gravity: f64,
}

/// Load of every joint (world order) in pose `(q, base)`; `feet` are the bodies that can be
/// the support.
pub(crate) fn joint_loads(
    desc: &RobotDesc,
    q: &[f64],
    base: &Isometry3<f64>,
    feet: &[usize],
) -> Vec<JointLoad> {
    let poses = desc.body_poses(q, base);
    let n = desc.bodies.len();
    // Children of each body, to collect subtrees.
    let mut children = vec![Vec::new(); n];
    for jd in &desc.joints {
        children[jd.parent_body].push(jd.child_body);
    }
    let g = Vector3::new(0.0, 0.0, -9.81);
    desc.joints
        .iter()
        .map(|jd| {
            let frame = poses[jd.parent_body] * jd.frame1;
            let axis = frame.rotation * Vector3::x();
            let p = frame.translation.vector;
            let mut in_subtree = vec![false; n];
            let mut stack = vec![jd.child_body];
            while let Some(b) = stack.pop() {
                in_subtree[b] = true;
                stack.extend(&children[b]);
            }
            let load = |side: bool| {
                let (mut inertia, mut torque) = (0.0, Vector3::zeros());
                for (b, body) in
                    desc.bodies.iter().enumerate().filter(|(b, _)| in_subtree[*b] == side)
                {
                    let c = poses[b] * nalgebra::Point3::from(body.com);
                    if jd.axis == JointAxis::LinX {
                        inertia += body.mass;
                        torque += body.mass * g;
                    } else {
                        let r = c.coords - p;
                        let r_perp = r - axis * r.dot(&axis);
                        let rot = poses[b].rotation.to_rotation_matrix();
                        let i_world = rot.matrix() * body.inertia * rot.matrix().transpose();
                        inertia += axis.dot(&(i_world * axis)) + body.mass * r_perp.norm_squared();
                        torque += r.cross(&(body.mass * g));
                    }
                }
                JointLoad { inertia, gravity: axis.dot(&torque).abs() }
            };
            let out = load(true);
            if feet.iter().any(|&f| in_subtree[f]) {
                let support = load(false);
                JointLoad {
                    inertia: out.inertia.max(support.inertia),
                    gravity: out.gravity.max(support.gravity),
                }
            } else {
                out
            }
        })
        .collect()
}

/// Every joint's gains (world order): its rule's, else derived, else the default.
pub(crate) fn joint_gains(
    desc: &RobotDesc,
    settings: &crate::settings::SimSettings,
    q: &[f64],
    base: &Isometry3<f64>,
    feet: &[usize],
) -> Vec<Gains> {
    let loads = settings.derived_gains.map(|_| joint_loads(desc, q, base, feet));
    desc.joints
        .iter()
        .enumerate()
        .map(|(j, jd)| {
            settings.rule_for(&jd.name).unwrap_or_else(|| match (&settings.derived_gains, &loads) {
                (Some(rule), Some(l)) => rule.gains(l[j].inertia, l[j].gravity),
                _ => settings.default_gains,
            })
        })
        .collect()
}
