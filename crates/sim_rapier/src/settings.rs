//! World settings: time steps, solver, PD gains, contacts and fall thresholds.

use serde::Deserialize;

use crate::error::SimError;
use crate::gains::DerivedGains;

/// PD gains of one joint's position motor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Stiffness k, N·m/rad (N/m for prismatic joints).
    pub stiffness: f64,
    /// Damping d, N·m·s/rad (N·s/m for prismatic joints).
    pub damping: f64,
}

impl Gains {
    /// Gains from stiffness and damping.
    pub const fn new(stiffness: f64, damping: f64) -> Gains {
        Gains { stiffness, damping }
    }
}

/// A foot's sole: the flat rectangle it stands on, from the robot config (`[frames]`'s sole
/// frame and `[feet]`'s size).
#[derive(Debug, Clone, PartialEq)]
pub struct Sole {
    /// The URDF link the sole frame is on.
    pub link: String,
    /// The sole frame in the link's frame: origin at the rectangle's centre on the sole
    /// plane, x forward (length), z out of the foot (up when standing).
    pub pose: nalgebra::Isometry3<f64>,
    /// Length along the sole's x, m.
    pub length: f64,
    /// Width along the sole's y, m.
    pub width: f64,
}

/// Gains for every joint whose name starts with `prefix`.
#[derive(Debug, Clone, PartialEq)]
pub struct GainRule {
    /// Joint-name prefix, e.g. `"RLEG"`.
    pub prefix: String,
    /// The gains of the matching joints.
    pub gains: Gains,
}

/// Settings of a [`crate::World`]. Build with [`SimSettings::builder`] or take
/// [`SimSettings::default`]; [`SimSettings::from_toml_str`] reads a robot config's
/// `[simulation]` section over the defaults.
///
/// Defaults (measured on the built-in `hrp2c`, see the crate README; the hrp2c config's
/// `[simulation]` section repeats the robot-specific ones):
///
/// | field | default | why |
/// |---|---|---|
/// | `dt` | 0.005 s | one Rapier step (collision detection, constraint set-up) per 5 ms control period |
/// | `substeps` | 1 | Rapier steps per control period |
/// | `solver_iterations` | 5 | Rapier's solver sub-steps per step: the dynamics advance in 1 ms sub-steps |
/// | gains | legs 20000/300, chest and head 1000/30, arms 300/5 | stiff legs hold single support |
/// | `default_gains` | 1000/30 | joints no rule names |
/// | `friction` | 0.9 | rubber soles on a hard floor, µ ≈ 0.8–1.0 |
/// | contact softness | 200 Hz, damping ratio 1 | stiff enough for single support, soft enough for 1 ms sub-steps |
/// | `fall_base_height` | 0.35 m | the hrp2c waist is at 0.65 m in half-sitting, ~0.5 m when crouched |
/// | `fall_tilt` | 45° | the waist stays near upright in every scenario |
/// | `feet` | `LLEG_LINK5`, `RLEG_LINK5` | the hrp2c foot links |
/// | `contact_force_threshold` | 5 N | a foot is in contact when it carries more than this |
///
/// `dt(0.001).substeps(5).solver_iterations(1)` gives 1 ms Rapier steps (collision
/// detection and fall checks every millisecond) with the same 1 ms dynamics, 10–15%
/// slower; it passes the same standing and single-support tests.
#[derive(Debug, Clone, PartialEq)]
pub struct SimSettings {
    /// Physics step, s: collision detection and one constraint solve (with
    /// `solver_iterations` sub-steps) per `dt`.
    pub dt: f64,
    /// Physics steps per control period; [`crate::World::step`] advances `dt · substeps`.
    pub substeps: usize,
    /// Rapier's `num_solver_iterations`: solver sub-steps per physics step (each sub-step
    /// rebuilds the multibody mass matrix and integrates positions).
    pub solver_iterations: usize,
    /// PD gains by joint-name prefix; the first matching rule wins.
    pub gain_rules: Vec<GainRule>,
    /// Gains of joints that no rule matches (when `derived_gains` is `None`).
    pub default_gains: Gains,
    /// Gains of joints that no rule matches derived from what each joint carries
    /// ([`DerivedGains`]); `None`: they take `default_gains`.
    pub derived_gains: Option<DerivedGains>,
    /// Coulomb friction coefficient of the ground, the props and the robot's colliders.
    pub friction: f64,
    /// Natural frequency of the contact constraints, Hz.
    pub contact_frequency: f64,
    /// Damping ratio of the contact constraints.
    pub contact_damping_ratio: f64,
    /// A fall is reported when the base origin is lower than this, m above the ground.
    pub fall_base_height: f64,
    /// A fall is reported when the base's z axis tilts more than this from the vertical, rad.
    pub fall_tilt: f64,
    /// The links carrying the soles, left then right. Their contacts are the foot forces;
    /// any other link touching the ground is a fall.
    pub feet: [String; 2],
    /// A foot is in contact when its normal force exceeds this, N.
    pub contact_force_threshold: f64,
    /// Joints at which the robot is cut into several multibodies: the subtree below each is
    /// its own multibody, hung from its parent by this joint as an impulse joint (same axis,
    /// limits and motor). A multibody's cost grows with its degrees of freedom squared, so a
    /// light limb on its own is much cheaper. Revolute or continuous joints only; names the
    /// URDF does not have are skipped (like gain rules that match nothing).
    pub split_joints: Vec<String>,
    /// The soles, left then right ([`SimSettings::flat_soles`]); `None`: not known (the
    /// built-in robot's settings, a world built without a robot config).
    pub soles: Option<[Sole; 2]>,
    /// A foot whose collision geometry includes a mesh also gets a flat plate of its sole
    /// rectangle (1 cm thick, its underside on the sole plane), so it stands on the sole the
    /// controller plans with. A mesh's underside is rarely flat: TALOS's foot hull rises
    /// 0.5–2 mm towards its edges, so the foot rocks on a patch a few cm across, and its CoP
    /// jumps between vertices. Feet of primitives (boxes, spheres) are taken as modelled.
    /// Needs [`SimSettings::soles`]; TOML `flat_soles`, default `true`.
    pub flat_soles: bool,
    /// Rapier's `num_internal_pgs_iterations`: constraint-solver iterations per sub-step.
    pub pgs_iterations: usize,
    /// A joint's limit constraint is handed to Rapier only while the joint is within this
    /// distance of the limit (rad, or m for prismatic joints) plus twice what it moved in the
    /// last control period; farther away the constraint could only have a zero impulse and
    /// costs a mass-matrix solve per sub-step for nothing. `f64::INFINITY`: always.
    pub limit_margin: f64,
    /// Package search folders for collision meshes, in order: `package://PKG/rest` is
    /// `<dir>/PKG/rest`; the entries of `ROS_PACKAGE_PATH` are searched after these (see
    /// [`urdf_load::MeshSearch`]). Empty by default.
    pub package_path: Vec<std::path::PathBuf>,
}

/// The built-in robot's PD gains: legs, torso and head, arms (STACK.md, measured).
fn default_gain_rules() -> Vec<GainRule> {
    let rule = |prefix: &str, k, d| GainRule { prefix: prefix.into(), gains: Gains::new(k, d) };
    vec![
        rule("RLEG", 20000.0, 300.0),
        rule("LLEG", 20000.0, 300.0),
        rule("CHEST", 1000.0, 30.0),
        rule("HEAD", 1000.0, 30.0),
        rule("RARM", 300.0, 5.0),
        rule("LARM", 300.0, 5.0),
    ]
}

impl Default for SimSettings {
    fn default() -> SimSettings {
        SimSettings {
            dt: 0.005,
            substeps: 1,
            solver_iterations: 3,
            gain_rules: default_gain_rules(),
            default_gains: Gains::new(1000.0, 30.0),
            derived_gains: None,
            friction: 0.9,
            contact_frequency: 200.0,
            contact_damping_ratio: 1.0,
            fall_base_height: 0.35,
            fall_tilt: std::f64::consts::FRAC_PI_4,
            feet: ["LLEG_LINK5".into(), "RLEG_LINK5".into()],
            contact_force_threshold: 5.0,
            split_joints: vec!["RARM_JOINT0".into(), "LARM_JOINT0".into()],
            soles: None,
            flat_soles: true,
            pgs_iterations: 8,
            limit_margin: 0.1,
            package_path: Vec::new(),
        }
    }
}

impl SimSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> SimSettingsBuilder {
        SimSettingsBuilder { settings: SimSettings::default() }
    }

    /// The control period advanced by one [`crate::World::step`], s.
    pub fn control_period(&self) -> f64 {
        self.dt * self.substeps as f64
    }

    /// The gains of joint `name`: the first rule whose prefix matches, else the default
    /// (which, with `derived_gains`, is only known in a world: see
    /// [`crate::World::joint_gains`]).
    pub fn gains_for(&self, name: &str) -> Gains {
        self.rule_for(name).unwrap_or(self.default_gains)
    }

    /// The gains of the first rule matching `name`.
    pub fn rule_for(&self, name: &str) -> Option<Gains> {
        self.gain_rules.iter().find(|r| name.starts_with(r.prefix.as_str())).map(|r| r.gains)
    }

    /// Settings for a robot other than the built-in one: the defaults without hrp2c's gain
    /// rules, split joints and foot links; the feet are `foot_links` and every joint's gains
    /// are derived from the robot ([`DerivedGains::default`]).
    pub fn for_robot(foot_links: [&str; 2]) -> SimSettings {
        SimSettings {
            gain_rules: Vec::new(),
            derived_gains: Some(DerivedGains::default()),
            feet: foot_links.map(str::to_string),
            split_joints: Vec::new(),
            ..SimSettings::default()
        }
    }

    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |msg: String| Err(SimError::Settings(msg));
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 0.1) {
            return bad(format!("dt = {} s must be in (0, 0.1]", self.dt));
        }
        if !(1..=1000).contains(&self.substeps) {
            return bad(format!("substeps = {} must be in 1..=1000", self.substeps));
        }
        if !(1..=100).contains(&self.solver_iterations) {
            return bad(format!(
                "solver_iterations = {} must be in 1..=100",
                self.solver_iterations
            ));
        }
        let gains_ok = |g: &Gains| {
            g.stiffness.is_finite()
                && g.damping.is_finite()
                && g.stiffness >= 0.0
                && g.damping >= 0.0
        };
        if !gains_ok(&self.default_gains) {
            return bad(format!("default gains {:?} must be finite and >= 0", self.default_gains));
        }
        for r in &self.gain_rules {
            if !gains_ok(&r.gains) {
                return bad(format!(
                    "gains of '{}' {:?} must be finite and >= 0",
                    r.prefix, r.gains
                ));
            }
        }
        let positive = [
            ("friction", self.friction, true),
            ("contact_frequency", self.contact_frequency, false),
            ("contact_damping_ratio", self.contact_damping_ratio, false),
            ("fall_tilt", self.fall_tilt, false),
            ("contact_force_threshold", self.contact_force_threshold, false),
        ];
        for (name, v, zero_ok) in positive {
            if !v.is_finite() || v < 0.0 || (v == 0.0 && !zero_ok) {
                return bad(format!("{name} = {v} must be finite and positive"));
            }
        }
        if !self.fall_base_height.is_finite() {
            return bad("fall_base_height must be finite".into());
        }
        if !(1..=100).contains(&self.pgs_iterations) {
            return bad(format!("pgs_iterations = {} must be in 1..=100", self.pgs_iterations));
        }
        if self.limit_margin.is_nan() || self.limit_margin < 0.0 {
            return bad(format!("limit_margin = {} must be >= 0", self.limit_margin));
        }
        if self.feet[0] == self.feet[1] {
            return bad(format!("the two feet are the same link '{}'", self.feet[0]));
        }
        for sole in self.soles.iter().flatten() {
            let t = sole.pose.translation.vector;
            let r = sole.pose.rotation.coords;
            let finite = t.iter().chain(r.iter()).all(|v| v.is_finite());
            let size = |v: f64| v.is_finite() && v > 0.0;
            if !(finite && size(sole.length) && size(sole.width)) {
                return bad(format!(
                    "sole on '{}': pose must be finite, length {} and width {} positive",
                    sole.link, sole.length, sole.width
                ));
            }
        }
        if let Some(d) = &self.derived_gains
            && !d.is_valid()
        {
            return bad(format!("derived gains {d:?} must be finite and positive"));
        }
        Ok(())
    }

    /// Reads the optional `[simulation]` section of a robot config (TOML text) over
    /// [`SimSettings::default`] (the built-in robot's). Keys: `dt`, `substeps`, `solver_iterations`, `friction`,
    /// `contact_frequency`, `contact_damping_ratio`, `fall_base_height`, `fall_tilt_deg`,
    /// `left_foot`, `right_foot`, `contact_force_threshold`, `default_gains = { k, d }`,
    /// `gains = [{ prefix, k, d }, ..]` (which replaces the default rules), `split_joints`,
    /// `pgs_iterations`, `limit_margin`, `flat_soles` and `derived_gains = { frequency, max_sag_deg,
    /// damping_ratio, min_stiffness }` (all optional). Other sections are ignored; unknown
    /// keys in `[simulation]` are errors.
    pub fn from_toml_str(text: &str) -> Result<SimSettings, SimError> {
        SimSettings::read_section(text, SimSettings::default())
    }

    /// Reads a robot config's `[simulation]` section over [`SimSettings::for_robot`]: a robot
    /// needs no section at all. Without `gains` and `default_gains`, every joint's gains are
    /// derived; with `gains` only, the joints they do not name are.
    pub fn from_robot_toml(text: &str, foot_links: [&str; 2]) -> Result<SimSettings, SimError> {
        SimSettings::read_section(text, SimSettings::for_robot(foot_links))
    }

    fn read_section(text: &str, defaults: SimSettings) -> Result<SimSettings, SimError> {
        #[derive(Deserialize)]
        struct File {
            simulation: Option<Section>,
        }
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct TomlGains {
            k: f64,
            d: f64,
        }
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct TomlRule {
            prefix: String,
            k: f64,
            d: f64,
        }
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct TomlDerived {
            frequency: Option<f64>,
            max_sag_deg: Option<f64>,
            damping_ratio: Option<f64>,
            min_stiffness: Option<f64>,
        }
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Section {
            dt: Option<f64>,
            substeps: Option<usize>,
            solver_iterations: Option<usize>,
            friction: Option<f64>,
            contact_frequency: Option<f64>,
            contact_damping_ratio: Option<f64>,
            fall_base_height: Option<f64>,
            fall_tilt_deg: Option<f64>,
            left_foot: Option<String>,
            right_foot: Option<String>,
            contact_force_threshold: Option<f64>,
            default_gains: Option<TomlGains>,
            gains: Option<Vec<TomlRule>>,
            split_joints: Option<Vec<String>>,
            pgs_iterations: Option<usize>,
            limit_margin: Option<f64>,
            flat_soles: Option<bool>,
            derived_gains: Option<TomlDerived>,
        }
        let file: File = toml::from_str(text)
            .map_err(|e| SimError::Settings(format!("[simulation] {}", toml_message(&e, text))))?;
        let mut s = defaults;
        let Some(sec) = file.simulation else {
            s.validate()?;
            return Ok(s);
        };
        macro_rules! take {
            ($($field:ident),*) => { $( if let Some(v) = sec.$field { s.$field = v; } )* };
        }
        take!(
            dt,
            substeps,
            solver_iterations,
            friction,
            contact_frequency,
            contact_damping_ratio,
            fall_base_height,
            contact_force_threshold,
            split_joints,
            pgs_iterations,
            limit_margin,
            flat_soles
        );
        if let Some(v) = sec.fall_tilt_deg {
            s.fall_tilt = v.to_radians();
        }
        if let Some(v) = sec.left_foot {
            s.feet[0] = v;
        }
        if let Some(v) = sec.right_foot {
            s.feet[1] = v;
        }
        if let Some(g) = sec.default_gains {
            if sec.derived_gains.is_some() {
                return Err(SimError::Settings(
                    "[simulation] gives both default_gains and derived_gains: joints no rule \
                     names take one or the other"
                        .into(),
                ));
            }
            s.default_gains = Gains::new(g.k, g.d);
            s.derived_gains = None;
        }
        if let Some(t) = sec.derived_gains {
            let mut d = s.derived_gains.unwrap_or_default();
            d.frequency = t.frequency.unwrap_or(d.frequency);
            d.max_sag = t.max_sag_deg.map_or(d.max_sag, f64::to_radians);
            d.damping_ratio = t.damping_ratio.unwrap_or(d.damping_ratio);
            d.min_stiffness = t.min_stiffness.unwrap_or(d.min_stiffness);
            s.derived_gains = Some(d);
        }
        if let Some(rules) = sec.gains {
            s.gain_rules = rules
                .into_iter()
                .map(|r| GainRule { prefix: r.prefix, gains: Gains::new(r.k, r.d) })
                .collect();
        }
        s.validate()?;
        Ok(s)
    }
}

/// Builder of [`SimSettings`]; [`SimSettingsBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct SimSettingsBuilder {
    settings: SimSettings,
}

impl SimSettingsBuilder {
    /// Physics step, s.
    pub fn dt(mut self, dt: f64) -> Self {
        self.settings.dt = dt;
        self
    }
    /// Physics steps per control period.
    pub fn substeps(mut self, substeps: usize) -> Self {
        self.settings.substeps = substeps;
        self
    }
    /// Rapier solver iterations (sub-steps) per physics step.
    pub fn solver_iterations(mut self, iterations: usize) -> Self {
        self.settings.solver_iterations = iterations;
        self
    }
    /// Sets the gains of joints starting with `prefix` (replacing an existing rule with the
    /// same prefix, else added after the others).
    pub fn gains(mut self, prefix: &str, stiffness: f64, damping: f64) -> Self {
        let gains = Gains::new(stiffness, damping);
        match self.settings.gain_rules.iter_mut().find(|r| r.prefix == prefix) {
            Some(r) => r.gains = gains,
            None => self.settings.gain_rules.push(GainRule { prefix: prefix.into(), gains }),
        }
        self
    }
    /// Removes every gain rule (all joints then take the default gains).
    pub fn clear_gains(mut self) -> Self {
        self.settings.gain_rules.clear();
        self
    }
    /// Gains of joints that no rule matches (and no derived gains).
    pub fn default_gains(mut self, stiffness: f64, damping: f64) -> Self {
        self.settings.default_gains = Gains::new(stiffness, damping);
        self.settings.derived_gains = None;
        self
    }
    /// Joints that no rule matches get gains derived from the robot with `rule`.
    pub fn derived_gains(mut self, rule: DerivedGains) -> Self {
        self.settings.derived_gains = Some(rule);
        self
    }
    /// Friction coefficient of every collider.
    pub fn friction(mut self, friction: f64) -> Self {
        self.settings.friction = friction;
        self
    }
    /// Contact stiffness as a natural frequency (Hz) and damping ratio.
    pub fn contact_softness(mut self, frequency: f64, damping_ratio: f64) -> Self {
        self.settings.contact_frequency = frequency;
        self.settings.contact_damping_ratio = damping_ratio;
        self
    }
    /// Base height below which the robot has fallen, m.
    pub fn fall_base_height(mut self, height: f64) -> Self {
        self.settings.fall_base_height = height;
        self
    }
    /// Base tilt beyond which the robot has fallen, rad.
    pub fn fall_tilt(mut self, angle: f64) -> Self {
        self.settings.fall_tilt = angle;
        self
    }
    /// The links carrying the soles.
    pub fn feet(mut self, left: &str, right: &str) -> Self {
        self.settings.feet = [left.into(), right.into()];
        self
    }
    /// Normal force above which a foot is in contact, N.
    pub fn contact_force_threshold(mut self, force: f64) -> Self {
        self.settings.contact_force_threshold = force;
        self
    }
    /// The joints at which the robot is cut into separate multibodies.
    pub fn split_joints(mut self, joints: &[&str]) -> Self {
        self.settings.split_joints = joints.iter().map(|j| j.to_string()).collect();
        self
    }
    /// Constraint-solver iterations per sub-step.
    pub fn pgs_iterations(mut self, iterations: usize) -> Self {
        self.settings.pgs_iterations = iterations;
        self
    }
    /// Distance from a joint limit within which its constraint is active (`f64::INFINITY`:
    /// always).
    pub fn limit_margin(mut self, margin: f64) -> Self {
        self.settings.limit_margin = margin;
        self
    }
    /// The soles, left then right ([`SimSettings::soles`]).
    pub fn soles(mut self, soles: [Sole; 2]) -> Self {
        self.settings.soles = Some(soles);
        self
    }
    /// Whether mesh feet get a flat plate of their sole ([`SimSettings::flat_soles`]).
    pub fn flat_soles(mut self, on: bool) -> Self {
        self.settings.flat_soles = on;
        self
    }
    /// Package search folders for collision meshes (replacing any given before).
    pub fn package_path(mut self, dirs: &[std::path::PathBuf]) -> Self {
        self.settings.package_path = dirs.to_vec();
        self
    }
    /// The validated settings.
    pub fn build(self) -> Result<SimSettings, SimError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}

/// A TOML error on one line: `line L, column C: message` where the parser knows the place.
fn toml_message(e: &toml::de::Error, text: &str) -> String {
    let message = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
    match e.span() {
        Some(span) => {
            let before = text.get(..span.start).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message,
    }
}
