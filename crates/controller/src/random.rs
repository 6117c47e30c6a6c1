//! A random user at the 6D mouse, and random shoves: the seeded sessions of the soak.
//!
//! A session is a random user at the 6D mouse for a fixed simulated time: a sequence of
//! gestures on all six axes (looking around, pushing the head forward, back and sideways at
//! up to full deflection so that the robot has to step, turning on the spot, lowering and
//! raising the head, mixed motions, pauses), each held for a random time and blended into the
//! next over 0.3–1 s. Pushes and turns far beyond the safe circle force steps, and pushes
//! that no safe step can follow make the stepper recover. Every random number comes from a
//! [`SplitMix64`] stream seeded by the session's seed, so a session is the same on every
//! machine and run; sessions run in parallel on std threads (the world is `Send`), each
//! depending only on its seed, so the report does not depend on the thread count.
//!
//! The random user is a reasonable one in two respects: the head is not lowered by more than
//! [`MAX_CROUCH`] below its start (the world's fall detection reads a base below 0.35 m as a
//! fall, and the controller's deepest squat goes below that), nor pitched or rolled beyond
//! what a person looking around does; the translations and the yaw are unbounded.

use crate::command::Command;
use crate::scenario::Scenario;
use crate::state::State;

/// How far the random user lowers the head at most, m (the `look-under-table` scenario
/// lowers the CoM about 0.18 m).
pub const MAX_CROUCH: f64 = 0.18;
/// How far the random user raises the head at most, m: above half-sitting the legs are soon
/// straight (a singularity the IK does not avoid).
pub const MAX_RAISE: f64 = -0.01;
/// How far the random user pitches the head down (nose down) at most, rad.
pub const MAX_PITCH_DOWN: f64 = 0.35;
/// How far the random user pitches the head up at most, rad.
pub const MAX_PITCH_UP: f64 = 0.2;
/// How far the random user rolls the head at most, rad: the head has no roll joint, so a
/// rolled head leans the whole body over one leg.
pub const MAX_ROLL: f64 = 0.1;

/// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014): a tiny deterministic generator, the same stream on every platform.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// −1 or +1 with equal probability.
    pub fn sign(&mut self) -> f64 {
        if self.next_u64() & 1 == 0 { -1.0 } else { 1.0 }
    }
}

/// The random intentions of one session: `duration` s of key rows, as a [`Scenario`] (linear
/// between keys; the controller's minimum-jerk filter smooths it further). [`RandomUser`]
/// limits them by what it sees.
pub fn random_session(seed: u64, duration: f64) -> Scenario {
    let mut rng = SplitMix64::new(seed);
    let mut keys: Vec<(f64, [f64; 6])> = vec![(0.0, [0.0; 6]), (0.5, [0.0; 6])];
    let mut t = 0.5;
    // The last gesture ends by `end`, so that letting go takes 0.5 s like every blend.
    let end = duration - 0.5;
    while t + 0.3 < end {
        let hold = rng.range(1.0, 6.0);
        let blend = rng.range(0.3, 1.0).min(end - t);
        let hold = hold.min(end - t - blend);
        let mut a = [0.0; 6];
        match rng.next_u64() % 8 {
            // Push the head: forward, back, sideways or diagonally, up to full deflection.
            0 | 1 => {
                let angle = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
                let m = rng.range(0.5, 1.0);
                a[0] = m * angle.cos();
                a[1] = m * angle.sin();
            }
            // Turn: yaw held, as in turn-on-spot.
            2 => a[5] = rng.sign() * rng.range(0.4, 1.0),
            // Walk and turn at once.
            3 => {
                a[0] = rng.range(-0.3, 1.0);
                a[5] = rng.sign() * rng.range(0.2, 0.8);
            }
            // Look around (pitch, yaw, roll).
            4 => {
                a[3] = rng.range(-0.4, 0.4);
                a[4] = rng.range(-0.6, 0.6);
                a[5] = rng.range(-0.6, 0.6);
            }
            // Lower or raise the head.
            5 => a[2] = rng.range(-0.8, 0.6),
            // Everything at once.
            6 => {
                for v in a.iter_mut() {
                    *v = rng.range(-0.7, 0.7);
                }
            }
            // Let go.
            _ => {}
        }
        keys.push((t + blend, a));
        keys.push((t + blend + hold, a));
        t += blend + hold;
    }
    // End with the mouse let go.
    keys.push((t + 0.5, [0.0; 6]));
    keys.retain(|k| k.0 <= duration);
    if keys.last().is_some_and(|k| k.0 < duration) {
        keys.push((duration, [0.0; 6]));
    }
    Scenario {
        name: format!("soak-{seed}"),
        description: format!("random steering, seed {seed}"),
        keys,
    }
}

/// The random user at the mouse: the seeded intentions of [`random_session`], let go on an
/// axis when the head, seen through the robot's state, has gone as far as a reasonable user
/// takes it in that direction (see the module docs). Deterministic: the commands depend only
/// on the seed and the states.
#[derive(Debug, Clone)]
pub struct RandomUser {
    intentions: Scenario,
    start_height: f64,
}

impl RandomUser {
    /// A user with the intentions of `seed` over `duration` s, for a controller whose initial
    /// state is `start`.
    pub fn new(seed: u64, duration: f64, start: &State) -> RandomUser {
        RandomUser {
            intentions: random_session(seed, duration),
            start_height: start.head.translation.z,
        }
    }

    /// The intentions (the unlimited script).
    pub fn intentions(&self) -> &Scenario {
        &self.intentions
    }

    /// The command at time `t` (s) given the controller's last state.
    pub fn command(&self, t: f64, state: &State) -> Command {
        let mut a = self.intentions.at(t).axes;
        let head = &state.head;
        let height = head.translation.z - self.start_height;
        let (roll, pitch, _) = head.rotation.euler_angles();
        // Rotations: let go of an axis that would turn the head further out.
        if (pitch >= MAX_PITCH_DOWN && a[4] > 0.0) || (pitch <= -MAX_PITCH_UP && a[4] < 0.0) {
            a[4] = 0.0;
        }
        if (roll >= MAX_ROLL && a[3] > 0.0) || (roll <= -MAX_ROLL && a[3] < 0.0) {
            a[3] = 0.0;
        }
        // Translations are in the head frame: at a height limit, take out the vertical part
        // of the motion with the z axis (or let go of it all).
        let r = head.rotation.to_rotation_matrix();
        let m = r.matrix();
        let up = m[(2, 0)] * a[0] + m[(2, 1)] * a[1] + m[(2, 2)] * a[2];
        if (height >= MAX_RAISE && up > 0.0) || (height <= -MAX_CROUCH && up < 0.0) {
            let z = -(m[(2, 0)] * a[0] + m[(2, 1)] * a[1]) / m[(2, 2)];
            if m[(2, 2)] > 0.5 && z.abs() <= 1.0 {
                a[2] = z;
            } else {
                a[0] = 0.0;
                a[1] = 0.0;
                a[2] = 0.0;
            }
        }
        Command::new(a)
    }
}

/// A shove on the robot's base: a horizontal force held for a while (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    /// Start, s.
    pub start: f64,
    /// Duration, s.
    pub duration: f64,
    /// Force on the base, N.
    pub force: nalgebra::Vector3<f64>,
}

impl Push {
    /// The force of the shove among `pushes` that acts at time `t` (s; half-open
    /// `[start, start + duration)`, to 1 ns), zero when none does.
    pub fn force_at(pushes: &[Push], t: f64) -> nalgebra::Vector3<f64> {
        pushes
            .iter()
            .find(|p| t >= p.start - 1e-9 && t < p.start + p.duration - 1e-9)
            .map_or(nalgebra::Vector3::zeros(), |p| p.force)
    }
}

/// Largest shove of a session, N (held 0.1–0.3 s: up to 15 N·s, a 0.26 m/s change of the
/// 58 kg robot's velocity if nothing held it).
pub const MAX_PUSH: f64 = 50.0;

/// The shoves of a session: one every 4–10 s, horizontal in a random direction, 20 N to
/// [`MAX_PUSH`], held 0.1–0.3 s. From its own stream of `seed`, independent of the user's.
pub fn random_pushes(seed: u64, duration: f64) -> Vec<Push> {
    let mut rng = SplitMix64::new(seed ^ 0x5055_5348_5055_5348);
    let mut pushes = Vec::new();
    let mut t = rng.range(2.0, 6.0);
    while t < duration - 1.0 {
        let angle = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
        let f = rng.range(20.0, MAX_PUSH);
        let held = rng.range(0.1, 0.3);
        pushes.push(Push {
            start: t,
            duration: held,
            force: nalgebra::Vector3::new(f * angle.cos(), f * angle.sin(), 0.0),
        });
        t += held + rng.range(4.0, 10.0);
    }
    pushes
}
