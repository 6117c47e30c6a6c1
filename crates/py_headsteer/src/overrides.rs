//! Overrides of a robot config from Python: a dict of `[stepping]`, `[controller]`,
//! `[ik_limits]` and `[simulation]` entries merged into the config's TOML document, which is
//! then parsed again by the same parsers as a file, so an override is checked exactly as the
//! TOML is. Each entry is first checked on its own, so that an error names the key.

use controller::{Config, Controller};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use simulation::SimulationSettings;
use toml::{Table, Value};
use wbik::{Robot, RobotConfig};

use crate::errors;

/// The sections an override may touch; the rest of a config (frames, half-sitting, feet,
/// URDF) describes the robot, not its tuning.
pub const SECTIONS: [&str; 4] = ["stepping", "controller", "ik_limits", "simulation"];

/// A Python value as TOML, or `None` for a type TOML has no word for.
fn value_of(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<Value> {
    let bad = |what: &str| {
        errors::config_message(&format!("override {key}: a {what} is not a TOML value"))
    };
    if obj.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        let v: i64 = obj.extract().map_err(|_| bad("integer this large"))?;
        return Ok(Value::Integer(v));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(Value::String(obj.extract()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return table_of(d, key).map(Value::Table);
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, item) in obj.try_iter()?.enumerate() {
            out.push(value_of(&item?, &format!("{key}[{i}]"))?);
        }
        return Ok(Value::Array(out));
    }
    // numpy scalars and other numbers: as a float if they say they are one.
    if let Ok(v) = obj.extract::<f64>() {
        return Ok(Value::Float(v));
    }
    let type_name = obj.get_type().name().map(|n| n.to_string()).unwrap_or_default();
    Err(bad(&type_name))
}

fn table_of(d: &Bound<'_, PyDict>, prefix: &str) -> PyResult<Table> {
    let mut t = Table::new();
    for (k, v) in d.iter() {
        let k: String = k
            .extract()
            .map_err(|_| errors::config_message(&format!("override {prefix}: keys must be str")))?;
        let path = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        t.insert(k, value_of(&v, &path)?);
    }
    Ok(t)
}

/// The overrides dict as a TOML table, its sections checked.
pub fn from_py(overrides: Option<&Bound<'_, PyAny>>) -> PyResult<Table> {
    let Some(obj) = overrides.filter(|o| !o.is_none()) else { return Ok(Table::new()) };
    let d = obj.cast::<PyDict>().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err("overrides must be a dict of config sections")
    })?;
    let t = table_of(d, "")?;
    for (section, v) in &t {
        if !SECTIONS.contains(&section.as_str()) {
            return Err(errors::config_message(&format!(
                "override section '{section}' is not one of {}",
                SECTIONS.join(", ")
            )));
        }
        if !v.is_table() {
            return Err(errors::config_message(&format!(
                "override {section} must be a dict of its keys"
            )));
        }
    }
    Ok(t)
}

/// `over` merged into `base`: tables key by key, anything else replaced.
fn merge(base: &mut Table, over: &Table) {
    for (k, v) in over {
        match (base.get_mut(k), v) {
            (Some(Value::Table(b)), Value::Table(o)) => merge(b, o),
            _ => {
                base.insert(k.clone(), v.clone());
            }
        }
    }
}

/// Every leaf of `t` as its own one-entry table, with its dotted path.
fn leaves(t: &Table, path: &str, out: &mut Vec<(String, Table)>) {
    for (k, v) in t {
        let p = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
        match v {
            Value::Table(sub) if !sub.is_empty() => {
                let mut inner = Vec::new();
                leaves(sub, &p, &mut inner);
                for (q, leaf) in inner {
                    let mut one = Table::new();
                    one.insert(k.clone(), Value::Table(leaf));
                    out.push((q, one));
                }
            }
            _ => {
                let mut one = Table::new();
                one.insert(k.clone(), v.clone());
                out.push((p, one));
            }
        }
    }
}

fn push_string(s: &str, out: &mut String) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
}

fn push_key(k: &str, out: &mut String) {
    let bare =
        !k.is_empty() && k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if bare { out.push_str(k) } else { push_string(k, out) }
}

/// A TOML value as text (inline tables): shortest round-trip floats, so that the text parses
/// back to the same bits.
fn push_value(v: &Value, out: &mut String) {
    match v {
        Value::String(s) => push_string(s, out),
        Value::Integer(i) => out.push_str(&i.to_string()),
        Value::Float(f) if f.is_nan() => out.push_str("nan"),
        Value::Float(f) if f.is_infinite() => out.push_str(if *f > 0.0 { "inf" } else { "-inf" }),
        Value::Float(f) => {
            let s = format!("{f:?}");
            out.push_str(&s);
            if !s.contains(['.', 'e', 'E']) {
                out.push_str(".0");
            }
        }
        Value::Boolean(b) => out.push_str(if *b { "true" } else { "false" }),
        Value::Datetime(d) => out.push_str(&d.to_string()),
        Value::Array(a) => {
            out.push('[');
            for (i, x) in a.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                push_value(x, out);
            }
            out.push(']');
        }
        Value::Table(t) => {
            out.push('{');
            for (i, (k, x)) in t.iter().enumerate() {
                out.push_str(if i > 0 { ", " } else { " " });
                push_key(k, out);
                out.push_str(" = ");
                push_value(x, out);
            }
            out.push_str(if t.is_empty() { "}" } else { " }" });
        }
    }
}

/// A document as TOML text, one top-level key a line.
fn to_text(doc: &Table) -> String {
    let mut out = String::new();
    for (k, v) in doc {
        push_key(k, &mut out);
        out.push_str(" = ");
        push_value(v, &mut out);
        out.push('\n');
    }
    out
}

/// A parser message without the line and column of the generated text (they would point
/// into a document the user never wrote).
fn without_place(msg: &str) -> String {
    let mut s = msg;
    // "...: line 3, column 12: message" somewhere in the chain.
    if let Some(i) = s.find("line ")
        && let Some(j) = s[i..].find(": ")
        && s[i..i + j].contains("column")
    {
        let (head, tail) = (&s[..i], &s[i + j + 2..]);
        return format!("{head}{tail}");
    }
    s = s.trim();
    s.to_string()
}

/// The config with `doc` as its text, checked by every parser of a loaded config: the robot
/// config (frames, `[ik_limits]` against the model), `[stepping]`, `[controller]`,
/// `[simulation]`, and the controller built from it (gait and stepper compatibility).
fn reparse(base: &Config, doc: &Table, build: bool) -> Result<Config, String> {
    let text = to_text(doc);
    let robot = &base.robot;
    let mut rc = RobotConfig::from_toml_str(&text, None).map_err(|e| e.to_string())?;
    rc.urdf = robot.config.urdf.clone();
    rc.validate(&robot.model).map_err(|e| e.to_string())?;
    let robot = Robot { model: robot.model.clone(), config: rc, urdf: robot.urdf.clone() };
    let config = Config::from_robot(robot).map_err(|e| e.to_string())?;
    SimulationSettings::for_config(&config)
        .and_then(|s| s.validate())
        .map_err(|e| e.to_string())?;
    if build {
        Controller::new(config.clone()).map_err(|e| e.to_string())?;
    }
    Ok(config)
}

/// `config` with `overrides` applied and checked; a bad entry raises `ConfigError` naming
/// its key. No overrides: `config` unchanged. `build`: also build a controller from the
/// result (the checks that only the controller makes, e.g. steps the walker can take); the
/// constructors of `Controller` and `Simulation` do that themselves.
pub fn apply(config: Config, overrides: &Table, build: bool) -> PyResult<Config> {
    if overrides.is_empty() {
        return Ok(config);
    }
    let doc: Table = toml::from_str(&config.robot.config.source)
        .map_err(|e| errors::config_message(&format!("robot config: {e}")))?;
    let mut one_by_one = Vec::new();
    leaves(overrides, "", &mut one_by_one);
    for (path, leaf) in &one_by_one {
        let mut d = doc.clone();
        merge(&mut d, leaf);
        reparse(&config, &d, false).map_err(|e| {
            errors::config_message(&format!("override {path}: {}", without_place(&e)))
        })?;
    }
    let mut d = doc;
    merge(&mut d, overrides);
    let keys: Vec<&str> = one_by_one.iter().map(|(p, _)| p.as_str()).collect();
    reparse(&config, &d, build).map_err(|e| {
        errors::config_message(&format!("overrides {}: {}", keys.join(", "), without_place(&e)))
    })
}
