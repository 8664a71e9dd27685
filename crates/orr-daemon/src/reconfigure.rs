//! Changing the recogniser's config while the service runs: from the Foxglove Parameters panel ([`crate::live`])
//! or from SIGHUP (re-reading `--config`). Every change is validated exactly like a config file
//! ([`Config::from_toml_str`]) and against what a running recogniser can take without a rebuild
//! ([`orr_core::RecognizerConfig::check_reconfigure`]), then queued; the service loop applies the queue between
//! two ticks, logs each change and records it, so that `orr-daemon replay` applies it at the same place.
//!
//! Parameters are named by their TOML keys: `recognizer.field.h`, `recognizer.recognition.n_consecutive`,
//! `recognizer.modalities[1].weight` (the modalities by index, as in the config's error messages).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use foxglove::websocket::{Parameter, ParameterValue, SetParametersResponder};

use crate::config::{Config, ConfigError};

/// Where a change came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChangeSource {
    /// A `setParameters` request of a Foxglove client.
    Foxglove,
    /// SIGHUP: `--config` read again.
    Sighup,
}

impl ChangeSource {
    /// The name in the log and the recording.
    pub fn name(self) -> &'static str {
        match self {
            ChangeSource::Foxglove => "foxglove",
            ChangeSource::Sighup => "sighup",
        }
    }
}

/// The config file `run` read, and the command line's overrides: what SIGHUP reads again.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Reload {
    /// `--config`.
    pub path: PathBuf,
    /// `--service-prefix`.
    pub service_prefix: Option<String>,
    /// `--record`.
    pub record: Option<PathBuf>,
}

impl Reload {
    /// Puts the command line's values over the file's.
    pub fn apply_overrides(&self, config: &mut Config) {
        if let Some(prefix) = &self.service_prefix {
            config.daemon.service_prefix = prefix.clone();
        }
        if let Some(record) = &self.record {
            config.daemon.record = Some(record.clone());
        }
    }
}

/// A validated change, waiting for the loop to apply it between two ticks.
#[derive(Debug)]
pub struct Change {
    /// The whole config after the change.
    pub config: Config,
    /// The keys whose values change (TOML keys, as the parameters are named).
    pub changed: Vec<String>,
    /// Where it came from.
    pub source: ChangeSource,
    /// The Foxglove request to answer once it is applied.
    pub reply: Option<Reply>,
}

/// A Foxglove set request to answer, and the names it set.
pub type Reply = (SetParametersResponder, Vec<String>);

/// The parameters of `config` called `names`.
pub fn named(config: &Config, names: &[String]) -> Vec<Parameter> {
    parameters(config).into_iter().filter(|p| names.contains(&p.name)).collect()
}

/// The leaves of the config's `[recognizer]` table by dotted key (tables joined by `.`, arrays of tables by
/// `[i]`); an array of numbers is one leaf.
pub fn leaves(config: &Config) -> BTreeMap<String, toml::Value> {
    let mut out = BTreeMap::new();
    if let Ok(doc) = toml::from_str::<toml::Table>(&config.recognizer.to_toml_string())
        && let Some(toml::Value::Table(t)) = doc.get("recognizer")
    {
        flatten("recognizer", t, &mut out);
    }
    out
}

fn flatten(prefix: &str, table: &toml::Table, out: &mut BTreeMap<String, toml::Value>) {
    for (key, value) in table {
        let name = format!("{prefix}.{key}");
        match value {
            toml::Value::Table(t) => flatten(&name, t, out),
            toml::Value::Array(a) if a.iter().all(toml::Value::is_table) && !a.is_empty() => {
                for (i, v) in a.iter().enumerate() {
                    if let toml::Value::Table(t) = v {
                        flatten(&format!("{name}[{i}]"), t, out);
                    }
                }
            }
            leaf => {
                out.insert(name, leaf.clone());
            }
        }
    }
}

/// The config's `[recognizer]` values as Foxglove parameters.
pub fn parameters(config: &Config) -> Vec<Parameter> {
    leaves(config).into_iter().filter_map(|(name, v)| to_parameter(name, &v)).collect()
}

fn to_parameter(name: String, v: &toml::Value) -> Option<Parameter> {
    Some(match v {
        toml::Value::Float(f) => Parameter::float64(name, *f),
        toml::Value::Integer(i) => Parameter::integer(name, *i),
        toml::Value::Boolean(b) => Parameter::bool(name, *b),
        toml::Value::String(s) => Parameter::string(name, s.clone()),
        toml::Value::Array(a) => Parameter::float64_array(name, a.iter().filter_map(toml::Value::as_float)),
        _ => return None,
    })
}

/// The value for `name` given by a client, as the TOML type the key has now.
fn to_toml(name: &str, current: &toml::Value, given: Option<&ParameterValue>) -> Result<toml::Value, ConfigError> {
    let invalid = |reason: String| ConfigError::Invalid { key: name.to_owned(), reason };
    let Some(given) = given else { return Err(invalid("cannot be unset".into())) };
    let number = |v: &ParameterValue| match v {
        ParameterValue::Float64(f) => Some(*f),
        ParameterValue::Integer(i) => Some(*i as f64),
        _ => None,
    };
    Ok(match (current, given) {
        (toml::Value::Float(_), v) if number(v).is_some() => toml::Value::Float(number(v).unwrap_or(f64::NAN)),
        (toml::Value::Integer(_), ParameterValue::Integer(i)) => toml::Value::Integer(*i),
        (toml::Value::Integer(_), ParameterValue::Float64(f)) if f.fract() == 0.0 && f.abs() < 9.0e15 => {
            toml::Value::Integer(*f as i64)
        }
        (toml::Value::Boolean(_), ParameterValue::Bool(b)) => toml::Value::Boolean(*b),
        (toml::Value::String(_), ParameterValue::String(s)) => toml::Value::String(s.clone()),
        (toml::Value::Array(a), ParameterValue::Array(items)) if items.len() == a.len() => {
            let floats: Option<Vec<toml::Value>> = items.iter().map(|v| number(v).map(toml::Value::Float)).collect();
            toml::Value::Array(floats.ok_or_else(|| invalid(format!("must be an array of {} numbers", a.len())))?)
        }
        (current, given) => {
            return Err(invalid(format!("must be {}, got {given:?}", kind(current))));
        }
    })
}

fn kind(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(_) => "a number".into(),
        toml::Value::Integer(_) => "an integer".into(),
        toml::Value::Boolean(_) => "a boolean".into(),
        toml::Value::String(_) => "a string".into(),
        toml::Value::Array(a) => format!("an array of {} numbers", a.len()),
        _ => "a table".into(),
    }
}

/// Sets one dotted key (as [`leaves`] names it) in a TOML document; whether it was there to set.
fn set_key(doc: &mut toml::Table, name: &str, value: toml::Value) -> bool {
    orr_core::toml_leaf_mut(doc, name).map(|slot| *slot = value).is_some()
}

/// `current` with the parameters set, validated like a config file and against a running recogniser.
///
/// # Errors
/// [`ConfigError`] naming the parameter and the rule, an unknown name, or a value that needs a restart.
pub fn with_parameters(current: &Config, set: &[Parameter]) -> Result<Config, ConfigError> {
    let known = leaves(current);
    let mut doc: toml::Table =
        toml::from_str(&current.to_toml_string()).map_err(|e| ConfigError::Parse(e.to_string()))?;
    for p in set {
        let Some(now) = known.get(&p.name) else {
            return Err(ConfigError::Invalid {
                key: p.name.clone(),
                reason: "is not a parameter: the parameters are the TOML keys of the [recognizer] table, \
                         e.g. recognizer.field.h"
                    .into(),
            });
        };
        let value = to_toml(&p.name, now, p.value.as_ref())?;
        if !set_key(&mut doc, &p.name, value) {
            return Err(ConfigError::Invalid { key: p.name.clone(), reason: "cannot be set".into() });
        }
    }
    let text = toml::to_string(&doc).map_err(|e| ConfigError::Parse(e.to_string()))?;
    let new = Config::from_toml_str(&text)?;
    check_live(current, &new)?;
    Ok(new)
}

/// Whether a running service can move from `current` to `new`: the `[daemon]` table must stay as it is and the
/// recogniser must take the new `[recognizer]` table without a rebuild.
///
/// # Errors
/// [`ConfigError::Invalid`] naming the first key that cannot change and why.
pub fn check_live(current: &Config, new: &Config) -> Result<(), ConfigError> {
    if new.daemon != current.daemon {
        let (a, b) = (toml::Value::try_from(&current.daemon), toml::Value::try_from(&new.daemon));
        let key = match (a, b) {
            (Ok(toml::Value::Table(a)), Ok(toml::Value::Table(b))) => {
                a.keys().chain(b.keys()).find(|k| a.get(*k) != b.get(*k)).cloned().unwrap_or_default()
            }
            _ => String::new(),
        };
        return Err(ConfigError::Invalid {
            key: format!("daemon.{key}"),
            reason: "cannot change while the service runs; restart it with the new value".into(),
        });
    }
    Ok(current.recognizer.check_reconfigure(&new.recognizer)?)
}

/// The keys whose values differ, in key order.
pub fn changed_keys(old: &Config, new: &Config) -> Vec<String> {
    let (a, b) = (leaves(old), leaves(new));
    a.keys().chain(b.keys().filter(|k| !a.contains_key(*k))).filter(|k| a.get(*k) != b.get(*k)).cloned().collect()
}

/// The config changes accepted so far and not yet applied, in the order they were accepted. Shared between the
/// service loop (which applies them and takes SIGHUP) and the Foxglove server (which takes parameter sets).
#[derive(Debug, Clone)]
pub struct Changes {
    inner: Arc<Inner>,
}

#[derive(Debug)]
struct Inner {
    /// The config after every accepted change (applied or queued): the base the next change is checked against.
    accepted: Mutex<Config>,
    queue: Mutex<Sender<Change>>,
}

/// The loop's end of [`Changes`].
#[derive(Debug)]
pub struct ChangeQueue {
    rx: Receiver<Change>,
}

impl ChangeQueue {
    /// The oldest change accepted and not yet taken, if any.
    pub fn next(&self) -> Option<Change> {
        self.rx.try_recv().ok()
    }
}

impl Changes {
    /// The shared state for a service running `config`, and the loop's queue.
    pub fn new(config: &Config) -> (Self, ChangeQueue) {
        let (tx, rx) = channel();
        (
            Self { inner: Arc::new(Inner { accepted: Mutex::new(config.clone()), queue: Mutex::new(tx) }) },
            ChangeQueue { rx },
        )
    }

    fn accepted(&self) -> MutexGuard<'_, Config> {
        self.inner.accepted.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// The config after every accepted change.
    pub fn current(&self) -> Config {
        self.accepted().clone()
    }

    /// Checks `make(current)` and, when it is good, queues it with `reply`; the check and the queueing happen
    /// under one lock, so changes are applied in the order they were checked, each against the one before. A
    /// refused change's `reply` is answered at once with the values still in force.
    fn submit(
        &self,
        source: ChangeSource,
        make: impl FnOnce(&Config) -> Result<Config, ConfigError>,
        reply: Option<Reply>,
    ) -> Result<Vec<String>, ConfigError> {
        let mut accepted = self.accepted();
        let new = match make(&accepted) {
            Ok(new) => new,
            Err(e) => {
                if let Some((responder, names)) = reply {
                    responder.respond(named(&accepted, &names));
                }
                return Err(e);
            }
        };
        let changed = changed_keys(&accepted, &new);
        *accepted = new.clone();
        let change = Change { config: new, changed: changed.clone(), source, reply };
        if let Err(unsent) = self.inner.queue.lock().unwrap_or_else(PoisonError::into_inner).send(change) {
            // The loop has stopped and nothing will apply the change: answer that nothing was applied.
            if let Some((responder, _)) = unsent.0.reply {
                responder.respond(Vec::new());
            }
        }
        Ok(changed)
    }

    /// Checks a Foxglove parameter set and queues it; the responder is answered once the loop has applied it,
    /// or at once with the values in force when the set is refused.
    ///
    /// # Errors
    /// Why it was refused; nothing was queued.
    pub fn submit_parameters(
        &self,
        set: &[Parameter],
        responder: SetParametersResponder,
    ) -> Result<Vec<String>, ConfigError> {
        let names: Vec<String> = set.iter().map(|p| p.name.clone()).collect();
        self.submit(ChangeSource::Foxglove, |c| with_parameters(c, set), Some((responder, names)))
    }

    /// Reads `path` again (as `--config` was read), applies `overrides` (the command line's), checks the result
    /// and queues it.
    ///
    /// # Errors
    /// Why the file was refused; nothing was queued.
    pub fn submit_file(&self, path: &Path, overrides: impl FnOnce(&mut Config)) -> Result<Vec<String>, ConfigError> {
        self.submit(
            ChangeSource::Sighup,
            |current| {
                let mut new = Config::from_file(path)?;
                overrides(&mut new);
                new.validate()?;
                check_live(current, &new)?;
                Ok(new)
            },
            None,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(name: &str, value: ParameterValue) -> Vec<Parameter> {
        vec![Parameter { name: name.into(), r#type: None, value: Some(value) }]
    }

    #[test]
    fn parameters_are_the_toml_keys() {
        let names: Vec<String> = parameters(&Config::default()).into_iter().map(|p| p.name).collect();
        for name in [
            "recognizer.field.h",
            "recognizer.field.tau_secs",
            "recognizer.recognition.n_consecutive",
            "recognizer.modalities[0].variance_m2",
            "recognizer.modalities[1].weight",
            "recognizer.table.cell_size_m",
            "recognizer.table_from_camera.translation_m",
        ] {
            assert!(names.iter().any(|n| n == name), "{name} missing from {names:?}");
        }
    }

    #[test]
    fn a_good_set_changes_only_its_key() {
        let config = Config::default();
        let new = with_parameters(&config, &set("recognizer.field.h", ParameterValue::Float64(-0.2))).unwrap();
        assert_eq!(new.recognizer.field.h, -0.2);
        assert_eq!(changed_keys(&config, &new), vec!["recognizer.field.h".to_owned()]);
        // An integer for a float key and an integral float for an integer key are taken.
        let new = with_parameters(&config, &set("recognizer.field.tau_secs", ParameterValue::Integer(1))).unwrap();
        assert_eq!(new.recognizer.field.tau_secs, 1.0);
        let new = with_parameters(&config, &set("recognizer.recognition.n_consecutive", ParameterValue::Float64(5.0)))
            .unwrap();
        assert_eq!(new.recognizer.recognition.n_consecutive, 5);
        let new =
            with_parameters(&config, &set("recognizer.modalities[1].weight", ParameterValue::Float64(2.0))).unwrap();
        assert_eq!(new.recognizer.modalities[1].weight, 2.0);
    }

    #[test]
    fn bad_sets_are_refused_with_the_key_and_the_rule() {
        let config = Config::default();
        let err = |name: &str, v: ParameterValue| with_parameters(&config, &set(name, v)).unwrap_err().to_string();
        let e = err("recognizer.field.tau_secs", ParameterValue::Float64(-1.0));
        assert!(e.contains("recognizer.field.tau_secs") && e.contains("> 0"), "{e}");
        let e = err("recognizer.recognition.n_consecutive", ParameterValue::Integer(0));
        assert!(e.contains("n_consecutive") && e.contains(">= 1"), "{e}");
        let e = err("recognizer.table.cell_size_m", ParameterValue::Float64(0.02));
        assert!(e.contains("recognizer.table") && e.contains("restart"), "{e}");
        let e = err("recognizer.field.hh", ParameterValue::Float64(0.0));
        assert!(e.contains("not a parameter"), "{e}");
        let e = err("recognizer.field.h", ParameterValue::String("low".into()));
        assert!(e.contains("must be a number"), "{e}");
        let e = err("recognizer.dt_secs", ParameterValue::Float64(0.05));
        assert!(e.contains("dt_secs") || e.contains("rate_hz"), "{e}");
    }

    #[test]
    fn a_file_that_changes_the_daemon_table_is_refused() {
        let config = Config::default();
        let mut new = config.clone();
        new.daemon.status_rate_hz = 2.0;
        let e = check_live(&config, &new).unwrap_err().to_string();
        assert!(e.contains("daemon.status_rate_hz"), "{e}");
    }
}
