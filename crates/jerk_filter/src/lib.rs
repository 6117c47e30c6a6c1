//! Discrete minimum-jerk filter for the 6D mouse input of headsteer.
//!
//! Sreenivasa et al., "Steering a humanoid robot by its head" (IROS 2009), smooth each of the six
//! mouse axes with the minimum-jerk model of Flash & Hogan (1985). This crate is that filter, for
//! any number of independent axes.
//!
//! # Model
//! Each axis has the state q = [x, v, a]: the filtered value, its rate and its second rate. Time is
//! in seconds; x has the unit of the input (in the controller a normalised velocity command in
//! [−1, 1], so x is a velocity command too), v that unit per second, a per second². Towards a
//! target x_f with the time D left to reach it, the minimum-jerk feedback law is
//!
//! ```text
//! x''' = (60/D³)(x_f − x) − (36/D²) v − (9/D) a
//! ```
//!
//! i.e. q' = F q + G x_f with F = [[0, 1, 0], [0, 0, 1], [−60/D³, −36/D², −9/D]] and
//! G = [0, 0, 60/D³]ᵀ. With D counting down to the end time it follows exactly the quintic
//! x₀ + (x_f − x₀)(10τ³ − 15τ⁴ + 6τ⁵), τ = t/T (see [`min_jerk_position`]).
//!
//! # Two discretisations ([`Discretization`])
//! Both advance q by one tick Δt (default 5 ms), holding x_f and D over the tick.
//!
//! * [`Discretization::Paper`]: the form printed in the paper, q(i+1) = A q(i) + B x_f with
//!   A = [[1, Δt, Δt²], [0, 1, Δt], [−60Δt/D³, −36Δt/D², 1 − 9Δt/D]], B = [0, 0, 60Δt/D³]ᵀ.
//!   This is A = I + ΔtF plus the one entry Δt², where a Taylor step of exp(ΔtF) would have
//!   Δt²/2 (and further Δt² terms elsewhere): a forward-Euler-like step, first-order accurate.
//!   Its eigenvalues are z = 1 + r s with r = Δt/D and s³ + 9s² + (36 + 60r)s + 60 = 0. The
//!   condition for a complex pair on the unit circle (Schur–Cohn, a₀² − a₀a₂ + a₁ − 1 = 0 for
//!   z³ + a₂z² + a₁z + a₀) reduces to r³(1296r − 264) = 0, and the real eigenvalue stays inside
//!   (0.66 at the boundary), so it is stable exactly for **Δt/D < 11/54 ≈ 0.2037**
//!   ([`PAPER_STABILITY_LIMIT`]), i.e. D > 4.91 Δt (24.5 ms at 5 ms). The tests check the
//!   spectral radius over that range. For comparison, numerically: plain forward Euler is stable
//!   for r < 0.325, the same matrix with Δt²/2 for r < 0.240.
//! * [`Discretization::Exact`] (**default**): the zero-order-hold discretisation,
//!   q(i+1) = x_f e₁ + Φ (q(i) − x_f e₁) with Φ = exp(ΔtF), computed by scaling and squaring
//!   a Taylor series on the dimensionless state [x, vD, aD²]. For a target held over the tick it is
//!   the continuous model sampled without error, and it is stable for every Δt/D because the
//!   continuous poles (−2.681 ± 3.050i, −3.638)/D lie in the left half plane.
//!
//! The default is `Exact`: it has no stability limit, it follows the continuous model the paper
//! builds on instead of adding an O(Δt) error to it (in receding mode a unit move in 0.5 s lands
//! within 5.1e-5 of the quintic, against 1.05e-2 for the paper's form), and it costs only one 3×3
//! exponential at construction in constant mode. `Paper` is there to reproduce the paper's
//! controller; at the default D in constant mode it strays from the continuous model by up to
//! 1.7e-2 on full-scale steps of the command (first order in Δt), the exact form by 5e-15.
//!
//! # Two horizons ([`Horizon`])
//! * [`Horizon::Constant`] (**default**): D = [`FilterSettings::duration`] at every tick. The
//!   filter is then a linear third-order low-pass of a moving target with unit DC gain, transfer
//!   function 60 / (D³s³ + 9D²s² + 36Ds + 60). This is how the controller smooths the rate
//!   command.
//! * [`Horizon::Receding`]: point-to-point moves. Each axis runs its own movement. A new movement
//!   starts on a tick whose target differs (`!=`) from the target of the axis's current movement
//!   (after [`MinJerkFilter::new`] or [`MinJerkFilter::reset`] that is the current position); it
//!   starts from the current state, whatever its rate, and lasts `duration`. On each tick D is the
//!   time left: the paper's form uses D at the start of the tick as printed, the exact form D at
//!   the middle of the tick, which makes it second-order accurate against the time-varying model.
//!   The tick that reaches or passes the end time (time left ≤ Δt, to a relative 1e-9 so a
//!   whole number of ticks ends on its last tick despite rounding) sets x = x_f, v = a = 0 exactly;
//!   the axis then holds until its target changes. As D → Δt the paper's form would leave its
//!   stable range (iterated as printed, a 3-tick move would overshoot to 2.2): on ticks with
//!   Δt/D ≥ 11/54, i.e. D < 4.91 Δt (the last three before the final tick), it takes the exact
//!   step instead, and moves of 2 to 40 ticks overshoot the target by at most 1.14 % of the span,
//!   and never fall below the start. The exact form computes one 3×3 exponential per tick for each
//!   distinct time left.
//!
//! # Lag
//! The lag L is the steady delay of the ramp response as the caller sees it: feeding
//! u_k = c·kΔt on the k-th call of [`MinJerkFilter::step`], the value that call returns settles to
//! c·(kΔt − L). The continuous model has the DC group delay (36/D²)/(60/D³) = 0.6 D. The tick
//! adds a discretisation term: L = 0.6 D − Δt/2 for `Exact` (the hold delays by Δt/2, the
//! returned value is one tick ahead; aliasing adds a term of order Δt⁴/D³, measured
//! −Δt⁴/(12D³) = −9e-11 s at the defaults) and exactly L = 0.6 D − Δt for `Paper` (from
//! e₁ᵀ(I − A)⁻¹e₁ − 1 ticks). The paper reports about 500 ms, so the default D is 5/6 s
//! (0.6 D = 0.5 s): 497.5 ms at 5 ms with `Exact`, 495 ms with `Paper`. See
//! [`FilterSettings::lag`].
//!
//! # Stop
//! [`MinJerkFilter::stop`] is the paper's stop: target zero, reached by a receding-horizon move of
//! [`FilterSettings::stop_time`] (default 0.25 s, the time the paper's head needed from full
//! speed) from the current state, in either horizon mode. The first tick at or after `stop_time`
//! returns exactly 0 with zero rate on every axis, from any state. From rest at any value the
//! decay is monotone without overshoot (it is the quintic). While the stop runs, targets are
//! checked but ignored; once every axis is at zero, [`MinJerkFilter::is_stopped`] is true and the
//! output stays 0 until a target with a non-zero entry arrives, which resumes normal filtering
//! from rest. [`MinJerkFilter::reset`] cancels a stop. From a moving state the stop is the
//! minimum-jerk path from that state and may first carry on: over full-scale bang-bang commands
//! (default settings) |x| rose at most 0.16 (constant mode) or 0.23 (receding mode, stopped
//! mid-move) above its value at the request, and never exceeded 1.02.
//!
//! # Errors and cost
//! Settings are validated by [`MinJerkFilter::new`]. A target or position of the wrong length or
//! with a NaN or infinite entry is refused with a [`FilterError`] and leaves the filter untouched.
//! `step` does not allocate: the state lives in vectors sized at construction. Results depend only
//! on the inputs (bit-identical on repeat).
//!
//! ```
//! use jerk_filter::{FilterSettings, MinJerkFilter};
//!
//! let mut filter = MinJerkFilter::new(FilterSettings::builder().axes(6).build()?)?;
//! let smoothed = filter.step(&[1.0, 0.0, 0.0, 0.0, -0.5, 0.0])?;
//! assert!(smoothed[0] > 0.0 && smoothed[0] < 1e-3);
//! filter.stop();
//! for _ in 0..50 {
//!     filter.step(&[1.0; 6])?; // ignored while the stop runs
//! }
//! assert!(filter.is_stopped() && filter.position().iter().all(|&x| x == 0.0));
//! # Ok::<(), jerk_filter::FilterError>(())
//! ```

mod discrete;

use discrete::Transition;

/// The paper's form is stable exactly for Δt/D below this value, 11/54 ≈ 0.2037 (see the crate
/// docs for the derivation).
pub const PAPER_STABILITY_LIMIT: f64 = 11.0 / 54.0;

/// Relative slack on "time left ≤ Δt", so that rounding in T − kΔt cannot add an extra tick.
const END_TOLERANCE: f64 = 1e-9;

/// How one tick of the continuous minimum-jerk model is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Discretization {
    /// The matrices printed in the paper (forward-Euler-like, stable for Δt/D < 11/54).
    Paper,
    /// Zero-order-hold discretisation via the matrix exponential (stable for any Δt/D).
    #[default]
    Exact,
}

/// How the time to the end position, D, is chosen on each tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Horizon {
    /// D = `duration` always: a third-order low-pass of a moving target.
    #[default]
    Constant,
    /// D counts down from `duration` to zero after each target change: Flash & Hogan's quintic.
    Receding,
}

/// Filter settings, a plain struct with a builder; validated by [`MinJerkFilter::new`].
///
/// ```
/// use jerk_filter::{Discretization, FilterSettings, Horizon};
/// let s = FilterSettings::builder()
///     .duration(0.8)
///     .axes(6)
///     .discretization(Discretization::Paper)
///     .horizon(Horizon::Receding)
///     .build()?;
/// assert_eq!(s.dt, 0.005);
/// # Ok::<(), jerk_filter::FilterError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterSettings {
    /// Tick Δt, s. Default 0.005 (the controller's 5 ms cycle).
    pub dt: f64,
    /// D, s: the constant horizon, or the length of a receding-horizon move. Default 5/6 s, which
    /// gives the paper's 500 ms lag (0.6 D) in constant mode.
    pub duration: f64,
    /// Number of independent axes. Default 6 (3 translations and 3 rotations of the mouse).
    pub axes: usize,
    /// Default [`Discretization::Exact`].
    pub discretization: Discretization,
    /// Default [`Horizon::Constant`].
    pub horizon: Horizon,
    /// Time from [`MinJerkFilter::stop`] to zero output, s. Default 0.25 (the paper's figure).
    pub stop_time: f64,
}

impl Default for FilterSettings {
    fn default() -> Self {
        Self {
            dt: 0.005,
            duration: 5.0 / 6.0,
            axes: 6,
            discretization: Discretization::Exact,
            horizon: Horizon::Constant,
            stop_time: 0.25,
        }
    }
}

impl FilterSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> FilterSettingsBuilder {
        FilterSettingsBuilder { settings: FilterSettings::default() }
    }

    /// A builder starting from these settings.
    pub fn into_builder(self) -> FilterSettingsBuilder {
        FilterSettingsBuilder { settings: self }
    }
}

/// Builds [`FilterSettings`]; [`FilterSettingsBuilder::build`] validates.
#[derive(Debug, Clone, Copy)]
pub struct FilterSettingsBuilder {
    settings: FilterSettings,
}

impl FilterSettingsBuilder {
    /// Sets the tick Δt, s.
    pub fn dt(mut self, dt: f64) -> Self {
        self.settings.dt = dt;
        self
    }

    /// Sets the horizon / move duration D, s.
    pub fn duration(mut self, duration: f64) -> Self {
        self.settings.duration = duration;
        self
    }

    /// Sets the number of axes.
    pub fn axes(mut self, axes: usize) -> Self {
        self.settings.axes = axes;
        self
    }

    /// Sets the discretisation.
    pub fn discretization(mut self, discretization: Discretization) -> Self {
        self.settings.discretization = discretization;
        self
    }

    /// Sets the horizon mode.
    pub fn horizon(mut self, horizon: Horizon) -> Self {
        self.settings.horizon = horizon;
        self
    }

    /// Sets the stop time, s.
    pub fn stop_time(mut self, stop_time: f64) -> Self {
        self.settings.stop_time = stop_time;
        self
    }

    /// The settings, validated.
    pub fn build(self) -> Result<FilterSettings, FilterError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}

impl FilterSettings {
    /// Lag L of constant-horizon mode, s, as defined in the crate docs: 0.6·D − Δt/2 for
    /// `Exact`, 0.6·D − Δt for `Paper`. With the defaults 0.4975 s.
    pub fn lag(&self) -> f64 {
        let tick = match self.discretization {
            Discretization::Paper => self.dt,
            Discretization::Exact => 0.5 * self.dt,
        };
        0.6 * self.duration - tick
    }

    /// Checks every field (the errors name the bad value).
    pub fn validate(&self) -> Result<(), FilterError> {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !positive(self.dt) {
            return Err(FilterError::InvalidTimeStep(self.dt));
        }
        if !positive(self.duration) {
            return Err(FilterError::InvalidDuration(self.duration));
        }
        if !positive(self.stop_time) {
            return Err(FilterError::InvalidStopTime(self.stop_time));
        }
        if self.axes == 0 {
            return Err(FilterError::NoAxes);
        }
        for (name, value) in [("duration", self.duration), ("stop_time", self.stop_time)] {
            if value < self.dt {
                return Err(FilterError::ShorterThanTick { name, value, dt: self.dt });
            }
        }
        if self.discretization == Discretization::Paper
            && self.horizon == Horizon::Constant
            && self.dt / self.duration >= PAPER_STABILITY_LIMIT
        {
            return Err(FilterError::UnstablePaperForm { dt: self.dt, duration: self.duration });
        }
        Ok(())
    }
}

/// Everything that can go wrong; the filter is unchanged whenever one is returned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FilterError {
    /// `dt` is not a finite positive number.
    #[error("time step dt must be finite and > 0 s, got {0}")]
    InvalidTimeStep(f64),
    /// `duration` is not a finite positive number.
    #[error("duration D must be finite and > 0 s, got {0}")]
    InvalidDuration(f64),
    /// `stop_time` is not a finite positive number.
    #[error("stop_time must be finite and > 0 s, got {0}")]
    InvalidStopTime(f64),
    /// `axes` is zero.
    #[error("the filter needs at least one axis")]
    NoAxes,
    /// `duration` or `stop_time` is shorter than one tick.
    #[error("{name} = {value} s is shorter than one tick (dt = {dt} s)")]
    ShorterThanTick {
        /// Which setting.
        name: &'static str,
        /// Its value, s.
        value: f64,
        /// The tick, s.
        dt: f64,
    },
    /// Paper form with a constant horizon and Δt/D ≥ 11/54: its iteration would diverge.
    #[error(
        "the paper's discretisation is unstable for dt/D = {dt}/{duration} >= 11/54 \
         (need D > 4.91 dt); use a longer duration or Discretization::Exact"
    )]
    UnstablePaperForm {
        /// The tick, s.
        dt: f64,
        /// The horizon D, s.
        duration: f64,
    },
    /// A target or position has the wrong number of entries.
    #[error("expected {expected} values (one per axis), got {got}")]
    WrongLength {
        /// Number of axes.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A target or position entry is NaN or infinite.
    #[error("value for axis {axis} is not finite: {value}")]
    NonFinite {
        /// Index of the first bad axis.
        axis: usize,
        /// The value.
        value: f64,
    },
}

/// The receding-horizon move an axis is running (or has finished).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Movement {
    target: f64,
    duration: f64,
    ticks: u64,
    done: bool,
}

impl Movement {
    fn at_rest(target: f64) -> Self {
        Self { target, duration: 0.0, ticks: 0, done: true }
    }

    fn new(target: f64, duration: f64) -> Self {
        Self { target, duration, ticks: 0, done: false }
    }
}

/// A bank of independent minimum-jerk filters, one per axis, sharing one set of settings.
#[derive(Debug, Clone)]
pub struct MinJerkFilter {
    settings: FilterSettings,
    /// The transition of constant-horizon mode (D = duration), computed once.
    constant: Transition,
    state: Vec<[f64; 3]>,
    position: Vec<f64>,
    movements: Vec<Movement>,
    stopping: bool,
    /// Last receding-horizon transition and the D it was built for: axes in step share it.
    cache: Option<(f64, Transition)>,
}

impl MinJerkFilter {
    /// Validates `settings` and builds a filter at rest at zero on every axis.
    pub fn new(settings: FilterSettings) -> Result<Self, FilterError> {
        settings.validate()?;
        let constant = match settings.discretization {
            Discretization::Paper => Transition::paper(settings.dt, settings.duration),
            Discretization::Exact => Transition::exact(settings.dt, settings.duration),
        };
        Ok(Self {
            settings,
            constant,
            state: vec![[0.0; 3]; settings.axes],
            position: vec![0.0; settings.axes],
            movements: vec![Movement::at_rest(0.0); settings.axes],
            stopping: false,
            cache: None,
        })
    }

    /// Advances every axis by one tick towards `target` (one entry per axis) and returns the
    /// filtered values x of all axes. During a stop the target is checked but ignored.
    pub fn step(&mut self, target: &[f64]) -> Result<&[f64], FilterError> {
        self.check(target)?;
        if self.stopping && self.is_stopped() && target.iter().any(|&t| t != 0.0) {
            self.stopping = false;
        }
        if !self.stopping && self.settings.horizon == Horizon::Constant {
            for (q, &xf) in self.state.iter_mut().zip(target) {
                self.constant.apply(q, xf);
            }
        } else {
            for (axis, &xf) in target.iter().enumerate() {
                if !self.stopping && xf != self.movements[axis].target {
                    self.movements[axis] = Movement::new(xf, self.settings.duration);
                }
                self.receding_tick(axis);
            }
        }
        for (x, q) in self.position.iter_mut().zip(&self.state) {
            *x = q[0];
        }
        Ok(&self.position)
    }

    /// Requests the stop: every axis goes to zero in `stop_time` (see the crate docs). Calling it
    /// again while a stop runs or holds does not restart the countdown.
    pub fn stop(&mut self) {
        if self.stopping {
            return;
        }
        self.stopping = true;
        for (movement, q) in self.movements.iter_mut().zip(&self.state) {
            *movement = if *q == [0.0; 3] {
                Movement::at_rest(0.0)
            } else {
                Movement::new(0.0, self.settings.stop_time)
            };
        }
    }

    /// True when a stop was requested and every axis has reached zero with zero rate.
    pub fn is_stopped(&self) -> bool {
        self.stopping && self.movements.iter().all(|m| m.done)
    }

    /// Puts every axis at rest at `position` (v = a = 0) and cancels any stop or move.
    pub fn reset(&mut self, position: &[f64]) -> Result<(), FilterError> {
        self.check(position)?;
        for (axis, &x) in position.iter().enumerate() {
            self.state[axis] = [x, 0.0, 0.0];
            self.position[axis] = x;
            self.movements[axis] = Movement::at_rest(x);
        }
        self.stopping = false;
        Ok(())
    }

    /// The state [x, v, a] of every axis (units: input, input/s, input/s²).
    pub fn state(&self) -> &[[f64; 3]] {
        &self.state
    }

    /// The filtered value x of every axis, as last returned by [`step`](Self::step).
    pub fn position(&self) -> &[f64] {
        &self.position
    }

    /// The validated settings.
    pub fn settings(&self) -> &FilterSettings {
        &self.settings
    }

    fn check(&self, values: &[f64]) -> Result<(), FilterError> {
        if values.len() != self.settings.axes {
            return Err(FilterError::WrongLength {
                expected: self.settings.axes,
                got: values.len(),
            });
        }
        match values.iter().position(|x| !x.is_finite()) {
            Some(axis) => Err(FilterError::NonFinite { axis, value: values[axis] }),
            None => Ok(()),
        }
    }

    /// One tick of the axis's receding-horizon movement (a finished movement holds).
    fn receding_tick(&mut self, axis: usize) {
        let dt = self.settings.dt;
        let movement = &mut self.movements[axis];
        if movement.done {
            return;
        }
        let left = movement.duration - movement.ticks as f64 * dt;
        movement.ticks += 1;
        if left <= dt * (1.0 + END_TOLERANCE) {
            movement.done = true;
            self.state[axis] = [movement.target, 0.0, 0.0];
            return;
        }
        let target = movement.target;
        let transition = match &self.cache {
            Some((d, t)) if *d == left => *t,
            _ => {
                let t = match self.settings.discretization {
                    Discretization::Paper if dt / left < PAPER_STABILITY_LIMIT => {
                        Transition::paper(dt, left)
                    }
                    // The exact step, also where the paper's form would be unstable.
                    _ => Transition::exact(dt, left - 0.5 * dt),
                };
                self.cache = Some((left, t));
                t
            }
        };
        transition.apply(&mut self.state[axis], target);
    }
}

/// Flash & Hogan's minimum-jerk path from rest at `x0` to rest at `xf`:
/// x0 + (xf − x0)(10τ³ − 15τ⁴ + 6τ⁵), with τ = t/T the normalised time, clamped to [0, 1].
pub fn min_jerk_position(x0: f64, xf: f64, tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    x0 + (xf - x0) * t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

/// Compiles the README's example.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
