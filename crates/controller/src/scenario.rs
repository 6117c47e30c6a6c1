//! The paper's scenarios as input scripts, and the measurements a run is judged by.
//!
//! A script is a text file of timed 6D commands, as a user would produce with the mouse: one
//! row per key time, `t, x, y, z, roll, pitch, yaw` (s, then axes in [−1, 1]); the command
//! between two rows is interpolated linearly and sampled every control period. `#` starts a
//! comment; the first comment line is the scenario's description.

use crate::command::Command;
use crate::error::ControllerError;

/// A named input script.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name (file stem).
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Key rows: time (s) and the six axes.
    pub keys: Vec<(f64, [f64; 6])>,
}

const BUILTIN: [(&str, &str); 3] = [
    ("turn-on-spot", include_str!("../../../scenarios/turn-on-spot.csv")),
    ("find-hidden-object", include_str!("../../../scenarios/find-hidden-object.csv")),
    ("look-under-table", include_str!("../../../scenarios/look-under-table.csv")),
];

impl Scenario {
    /// The names of the built-in scenarios (the paper's three).
    pub fn names() -> impl Iterator<Item = &'static str> {
        BUILTIN.iter().map(|(n, _)| *n)
    }

    /// A built-in scenario by name.
    pub fn builtin(name: &str) -> Result<Scenario, ControllerError> {
        let (_, text) = BUILTIN.iter().find(|(n, _)| *n == name).ok_or_else(|| {
            let known: Vec<&str> = Scenario::names().collect();
            ControllerError::Scenario(format!(
                "unknown scenario '{name}' (known: {})",
                known.join(", ")
            ))
        })?;
        Scenario::parse(name, text)
    }

    /// Parses a script.
    pub fn parse(name: &str, text: &str) -> Result<Scenario, ControllerError> {
        let bad = |line: usize, what: String| {
            ControllerError::Scenario(format!("{name}, line {line}: {what}"))
        };
        let mut description = String::new();
        let mut keys: Vec<(f64, [f64; 6])> = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let (data, comment) = raw.split_once('#').unwrap_or((raw, ""));
            if description.is_empty() && !comment.trim().is_empty() && data.trim().is_empty() {
                description = comment.trim().to_string();
            }
            let data = data.trim();
            if data.is_empty() {
                continue;
            }
            let fields: Vec<&str> = data.split(',').map(str::trim).collect();
            if fields.len() != 7 {
                return Err(bad(line, format!("expected 7 fields, found {}", fields.len())));
            }
            let mut v = [0.0; 7];
            for (k, f) in fields.iter().enumerate() {
                v[k] = f.parse::<f64>().map_err(|_| bad(line, format!("'{f}' is not a number")))?;
                if !v[k].is_finite() {
                    return Err(bad(line, format!("'{f}' is not finite")));
                }
            }
            let mut axes = [0.0; 6];
            axes.copy_from_slice(&v[1..]);
            Command::new(axes).validate().map_err(|e| bad(line, e.to_string()))?;
            if let Some((t_prev, _)) = keys.last()
                && v[0] <= *t_prev
            {
                return Err(bad(line, "times must increase".into()));
            }
            if v[0] < 0.0 || v[0] > 3600.0 {
                return Err(bad(line, format!("time {} s is outside [0, 3600]", v[0])));
            }
            keys.push((v[0], axes));
        }
        if keys.len() < 2 {
            return Err(ControllerError::Scenario(format!("{name}: needs at least two rows")));
        }
        Ok(Scenario { name: name.to_string(), description, keys })
    }

    /// Duration (s): the last key's time.
    pub fn duration(&self) -> f64 {
        self.keys.last().map_or(0.0, |k| k.0)
    }

    /// The command at time `t` (linear between keys, held outside them).
    pub fn at(&self, t: f64) -> Command {
        let k = &self.keys;
        if t <= k[0].0 {
            return Command::new(k[0].1);
        }
        for w in k.windows(2) {
            let ((t0, a0), (t1, a1)) = (w[0], w[1]);
            if t <= t1 {
                let s = (t - t0) / (t1 - t0);
                let mut axes = [0.0; 6];
                for i in 0..6 {
                    axes[i] = a0[i] + s * (a1[i] - a0[i]);
                }
                return Command::new(axes);
            }
        }
        Command::new(k[k.len() - 1].1)
    }

    /// The commands of every control tick (period `dt`), from `dt` to the duration.
    pub fn commands(&self, dt: f64) -> Vec<Command> {
        let n = (self.duration() / dt).round() as usize;
        (1..=n).map(|i| self.at(i as f64 * dt)).collect()
    }
}
