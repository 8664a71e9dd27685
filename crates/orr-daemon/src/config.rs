//! The daemon's configuration: a `[daemon]` table (this crate) next to the `[recognizer]` table (orr-core),
//! parsed from TOML with unknown keys refused, and validated into typed values.

use std::path::PathBuf;
use std::time::Duration;

use orr_core::RecognizerConfig;
use serde::{Deserialize, Serialize};

/// The shipped paper preset (`configs/paper.toml`); a test checks that its `[daemon]` table is the daemon's defaults
/// and its `[recognizer]` table `RecognizerConfig::paper()`. The default recogniser is the recommended preset.
pub const PAPER_TOML: &str = include_str!("../../../configs/paper.toml");

/// A configuration that cannot be used: the dotted key and the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// The text is not TOML of the expected shape (unknown key or table, wrong type).
    #[error("{0}")]
    Parse(String),
    /// A value breaks its rule.
    #[error("{key}: {reason}")]
    Invalid {
        /// Dotted key, e.g. `daemon.field_rate_hz`.
        key: String,
        /// What is wrong, with the value given.
        reason: String,
    },
    /// The file cannot be read.
    #[error("cannot read {path}: {reason}")]
    Io {
        /// The file.
        path: String,
        /// The OS error.
        reason: String,
    },
}

impl From<orr_core::ConfigError> for ConfigError {
    fn from(e: orr_core::ConfigError) -> Self {
        match e {
            orr_core::ConfigError::Parse(m) => ConfigError::Parse(m),
            orr_core::ConfigError::Invalid { key, reason } => ConfigError::Invalid { key, reason },
            other => ConfigError::Parse(other.to_string()),
        }
    }
}

/// The most field cells the daemon accepts (`recognizer.table`): 262144, e.g. 5.12 m x 5.12 m at 1 cm. A
/// larger grid would pass orr-core's rules but make every tick slow and the fields' memory large.
pub const MAX_FIELD_CELLS: usize = 1 << 18;

/// The most field cells over all persons (`recognizer.max_persons` x cells of the grid): 2097152, about 8 MiB
/// per activation array, so that the fields of all persons fit in a bounded amount of memory.
pub const MAX_TOTAL_CELLS: usize = 1 << 21;

/// The most ticks per second the daemon runs (`1 / recognizer.dt_secs`).
pub const MAX_RATE_HZ: f64 = 1000.0;

/// When the daemon runs the recogniser (`daemon.tick_mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TickMode {
    /// Every `recognizer.dt_secs` (the paper's 0.1 s, 10 Hz); every tick advances the fields by `dt_secs`. A
    /// cue waits for the next tick.
    #[default]
    Fixed,
    /// As soon as cues arrive (after draining every input), at most once per `event_min_interval_secs`, and
    /// after `recognizer.dt_secs` without a tick; each tick advances the fields by the time since the previous tick,
    /// at most `recognizer.dt_secs`.
    Event,
}

impl TickMode {
    /// The name used in the config.
    pub fn name(self) -> &'static str {
        match self {
            TickMode::Fixed => "fixed",
            TickMode::Event => "event",
        }
    }
}

/// The `[daemon]` table. `Default` is the shipped preset.
///
/// The tick rate is not a key of its own: it is `1 / recognizer.dt_secs` ([`Config::rate_hz`]), since every
/// tick advances the fields by `dt_secs`. An old config's `rate_hz` is still read if it equals that, and
/// refused naming `daemon.rate_hz` otherwise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DaemonConfig {
    /// Prefix of the service names (`<prefix>/cues`, ...).
    pub service_prefix: String,
    /// When to tick: `"fixed"` (every `recognizer.dt_secs`) or `"event"` (on cues, and every `dt_secs`
    /// without).
    pub tick_mode: TickMode,
    /// In event mode, the least time between two ticks, seconds (bounds the tick rate under a flood of cues).
    pub event_min_interval_secs: f64,
    /// Rate of `<prefix>/field` and of the recorded grid and scene, Hz; 0 turns them off.
    pub field_rate_hz: f64,
    /// The person whose field is published (the `FieldInfo` header carries no person id).
    pub field_person_id: u32,
    /// Rate of `<prefix>/status`, Hz.
    pub status_rate_hz: f64,
    /// Period of the summary log line, seconds.
    pub summary_secs: f64,
    /// A stamp further ahead of the daemon's clock than this is rejected (`stamp_in_future`), seconds.
    pub stamp_tolerance_secs: f64,
    /// Record to this MCAP file (none: no recording); `run --record` overrides it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub record: Option<PathBuf>,
    /// Start a new recording file after this many MiB; 0: never.
    pub record_rotate_mb: u64,
    /// Start a new recording file after this many seconds; 0: never.
    pub record_rotate_secs: u64,
    /// Close the current chunk and flush the file this often, seconds (a crash loses at most this much).
    pub record_flush_secs: f64,
}

impl Default for DaemonConfig {
    fn default() -> Self {
        Self {
            service_prefix: orr_msgs::DEFAULT_PREFIX.to_owned(),
            tick_mode: TickMode::Fixed,
            event_min_interval_secs: 0.001,
            field_rate_hz: 2.0,
            field_person_id: 0,
            status_rate_hz: 1.0,
            summary_secs: 10.0,
            stamp_tolerance_secs: 1.0,
            record: None,
            record_rotate_mb: 0,
            record_rotate_secs: 0,
            record_flush_secs: 1.0,
        }
    }
}

impl DaemonConfig {
    /// Checks every rule against the recogniser's config; the error names the first key that breaks one.
    ///
    /// # Errors
    /// [`ConfigError::Invalid`] with the dotted key and the reason.
    pub fn validate(&self, recognizer: &RecognizerConfig) -> Result<(), ConfigError> {
        let bad = |key: &str, reason: String| Err(ConfigError::Invalid { key: format!("daemon.{key}"), reason });
        if let Err(e) = orr_msgs::Services::new(&self.service_prefix) {
            return bad("service_prefix", e.to_string());
        }
        let period = recognizer.dt_secs;
        let rate_hz = 1.0 / period;
        if !(rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= MAX_RATE_HZ) {
            return Err(ConfigError::Invalid {
                key: "recognizer.dt_secs".into(),
                reason: format!(
                    "the daemon ticks every dt_secs, at most {MAX_RATE_HZ} times a second: must be >= {} s, got {period}",
                    1.0 / MAX_RATE_HZ
                ),
            });
        }
        if !(self.event_min_interval_secs.is_finite()
            && self.event_min_interval_secs >= 0.0
            && self.event_min_interval_secs <= period)
        {
            return bad(
                "event_min_interval_secs",
                format!("must be in [0, recognizer.dt_secs = {period}] s, got {}", self.event_min_interval_secs),
            );
        }
        if !(self.field_rate_hz.is_finite() && self.field_rate_hz >= 0.0 && self.field_rate_hz <= rate_hz) {
            return bad(
                "field_rate_hz",
                format!(
                    "must be in [0, 1 / recognizer.dt_secs = {rate_hz}] Hz (the tick rate), got {}",
                    self.field_rate_hz
                ),
            );
        }
        if !(self.status_rate_hz.is_finite() && self.status_rate_hz > 0.0 && self.status_rate_hz <= rate_hz) {
            return bad(
                "status_rate_hz",
                format!(
                    "must be in (0, 1 / recognizer.dt_secs = {rate_hz}] Hz (the tick rate), got {}",
                    self.status_rate_hz
                ),
            );
        }
        for (key, v) in [("summary_secs", self.summary_secs), ("record_flush_secs", self.record_flush_secs)] {
            if !(v.is_finite() && v > 0.0) {
                return bad(key, format!("must be finite and > 0 s, got {v}"));
            }
        }
        if !(self.stamp_tolerance_secs.is_finite() && self.stamp_tolerance_secs >= 0.0) {
            return bad(
                "stamp_tolerance_secs",
                format!("must be finite and >= 0 s, got {}", self.stamp_tolerance_secs),
            );
        }
        if self.record.as_ref().is_some_and(|p| p.as_os_str().is_empty()) {
            return bad("record", "must be a file path (leave the key out for no recording), got \"\"".into());
        }
        if self.record_rotate_mb > 1 << 20 {
            return bad(
                "record_rotate_mb",
                format!("must be at most 1048576 MiB (0: off), got {}", self.record_rotate_mb),
            );
        }
        if usize::try_from(self.field_person_id).map_or(true, |id| id >= recognizer.max_persons) {
            return bad(
                "field_person_id",
                format!(
                    "must be below recognizer.max_persons = {}, got {}",
                    recognizer.max_persons, self.field_person_id
                ),
            );
        }
        if let Ok(grid) = recognizer.grid() {
            let cells = grid.cells();
            if cells > MAX_FIELD_CELLS {
                return Err(ConfigError::Invalid {
                    key: "recognizer.table".into(),
                    reason: format!(
                        "the field would have {} x {} = {cells} cells, at most {MAX_FIELD_CELLS} are allowed",
                        grid.rows, grid.cols
                    ),
                });
            }
            let total = cells.saturating_mul(recognizer.max_persons);
            if total > MAX_TOTAL_CELLS {
                return Err(ConfigError::Invalid {
                    key: "recognizer.max_persons".into(),
                    reason: format!(
                        "{} persons x {cells} cells = {total} field cells, at most {MAX_TOTAL_CELLS} are allowed",
                        recognizer.max_persons
                    ),
                });
            }
        }
        Ok(())
    }
}

/// Reads the key `daemon.rate_hz` of configs written before the tick rate was derived from
/// `recognizer.dt_secs`: it is removed from the table, and must equal `1 / dt_secs`.
fn take_legacy_rate_hz(daemon: &mut toml::Table, recognizer: &RecognizerConfig) -> Result<(), ConfigError> {
    let Some(value) = daemon.remove("rate_hz") else {
        return Ok(());
    };
    let derived = 1.0 / recognizer.dt_secs;
    let given = value.as_float().or_else(|| value.as_integer().map(|i| i as f64));
    match given {
        Some(hz) if (hz - derived).abs() <= 1e-6 * derived => Ok(()),
        _ => Err(ConfigError::Invalid {
            key: "daemon.rate_hz".into(),
            reason: format!(
                "the tick rate is 1 / recognizer.dt_secs = {derived} Hz (the field advances dt_secs per tick): \
                 remove this key and set recognizer.dt_secs instead, got {value}"
            ),
        }),
    }
}

/// The whole file: `[daemon]` and `[recognizer]`, validated. `Default`: the daemon's defaults and the
/// recommended recogniser preset.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Config {
    /// The `[daemon]` table.
    pub daemon: DaemonConfig,
    /// The `[recognizer]` table.
    pub recognizer: RecognizerConfig,
}

impl Config {
    /// Parses and validates a TOML document with optional `[daemon]` and `[recognizer]` tables (a missing
    /// table means its defaults); any other top-level key is an error.
    ///
    /// # Errors
    /// [`ConfigError`] naming the key and the reason.
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        let mut doc: toml::Table = toml::from_str(text).map_err(|e| ConfigError::Parse(e.to_string()))?;
        let daemon = doc.remove("daemon");
        doc.remove("recognizer");
        if let Some(key) = doc.keys().next() {
            return Err(ConfigError::Parse(format!(
                "unknown top-level key `{key}`, expected the tables [daemon] and [recognizer]"
            )));
        }
        let recognizer = RecognizerConfig::from_toml_str(text)?;
        let daemon = match daemon {
            None => DaemonConfig::default(),
            Some(toml::Value::Table(mut table)) => {
                take_legacy_rate_hz(&mut table, &recognizer)?;
                DaemonConfig::deserialize(table).map_err(|e| ConfigError::Parse(format!("in [daemon]: {e}")))?
            }
            Some(value) => {
                DaemonConfig::deserialize(value).map_err(|e| ConfigError::Parse(format!("in [daemon]: {e}")))?
            }
        };
        daemon.validate(&recognizer)?;
        Ok(Self { daemon, recognizer })
    }

    /// Reads and validates a file.
    ///
    /// # Errors
    /// [`ConfigError::Io`] when it cannot be read, else as [`Config::from_toml_str`].
    pub fn from_file(path: &std::path::Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ConfigError::Io { path: path.display().to_string(), reason: e.to_string() })?;
        Self::from_toml_str(&text)
    }

    /// The config as a TOML document (`[daemon]` then `[recognizer]`); parses back to an equal config.
    pub fn to_toml_string(&self) -> String {
        #[derive(Serialize)]
        struct Doc<'a> {
            daemon: &'a DaemonConfig,
        }
        let daemon =
            toml::to_string_pretty(&Doc { daemon: &self.daemon }).unwrap_or_else(|e| format!("# cannot render: {e}\n"));
        format!("{daemon}\n{}", self.recognizer.to_toml_string())
    }

    /// Recogniser ticks per second: `1 / recognizer.dt_secs`. In event mode the least tick rate: a tick at the
    /// latest one period after the previous one.
    pub fn rate_hz(&self) -> f64 {
        1.0 / self.recognizer.dt_secs
    }

    /// The tick period, `recognizer.dt_secs`.
    pub fn tick_period(&self) -> Duration {
        Duration::from_secs_f64(self.recognizer.dt_secs)
    }

    /// Checks both tables.
    ///
    /// # Errors
    /// [`ConfigError::Invalid`] naming the first key that breaks a rule.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.recognizer.validate()?;
        self.daemon.validate(&self.recognizer)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_paper_toml_equals_the_defaults() {
        let shipped = Config::from_toml_str(PAPER_TOML).unwrap();
        assert_eq!(shipped.daemon, DaemonConfig::default());
        assert_eq!(shipped.recognizer, RecognizerConfig::paper());
        assert_eq!(Config::default().recognizer, RecognizerConfig::recommended(), "the default is the recommended");
    }

    #[test]
    fn rendered_config_parses_back() {
        let mut config = Config::default();
        config.daemon.record = Some("/tmp/x.mcap".into());
        config.daemon.record_rotate_secs = 60;
        assert_eq!(Config::from_toml_str(&config.to_toml_string()).unwrap(), config);
        assert_eq!(Config::from_toml_str("").unwrap(), Config::default());
    }

    #[test]
    fn errors_name_the_key() {
        let err = |text: &str| Config::from_toml_str(text).unwrap_err().to_string();
        assert!(err("[daemon]\nrat_hz = 10.0\n").contains("rat_hz"), "{}", err("[daemon]\nrat_hz = 10.0\n"));
        assert!(err("[daemon]\nrate_hz = 20.0\n").contains("daemon.rate_hz"));
        assert!(err("[daemon]\nrate_hz = \"fast\"\n").contains("daemon.rate_hz"));
        assert!(err("[daemon]\nfield_rate_hz = -1.0\n").contains("daemon.field_rate_hz"));
        assert!(err("[daemon]\nservice_prefix = \"\"\n").contains("daemon.service_prefix"));
        assert!(err("[deamon]\n").contains("deamon"));
        assert!(err("[recognizer.field]\ntau_secs = -1.0\n").contains("recognizer.field.tau_secs"));
        let e = err("[recognizer]\ndt_secs = 0.05\n[daemon]\nrate_hz = 10.0\n");
        assert!(e.contains("daemon.rate_hz") && e.contains("20 Hz"), "{e}");
        assert!(err("[recognizer]\ndt_secs = 0.0001\n").contains("recognizer.dt_secs"));
        assert!(err("[daemon]\nfield_rate_hz = 11.0\n").contains("daemon.field_rate_hz"));
        assert!(err("[daemon]\ntick_mode = \"events\"\n").contains("tick_mode"));
        assert!(err("[daemon]\nevent_min_interval_secs = -0.001\n").contains("daemon.event_min_interval_secs"));
        assert!(err("[daemon]\nevent_min_interval_secs = 0.2\n").contains("daemon.event_min_interval_secs"));
    }

    #[test]
    fn the_tick_rate_is_derived_from_dt_and_an_old_equal_rate_hz_is_still_read() {
        let config = Config::from_toml_str("[recognizer]\ndt_secs = 0.05\n").unwrap();
        assert_eq!(config.rate_hz(), 20.0);
        assert_eq!(config.tick_period(), Duration::from_millis(50));
        let old = Config::from_toml_str("[recognizer]\ndt_secs = 0.05\n[daemon]\nrate_hz = 20.0\n").unwrap();
        assert_eq!(old, config);
        assert_eq!(Config::from_toml_str("[daemon]\nrate_hz = 10\n").unwrap(), Config::default());
        let text = Config::default().to_toml_string();
        assert!(!text.lines().any(|l| l.starts_with("rate_hz")), "no key of its own:\n{text}");
    }

    #[test]
    fn the_tick_mode_defaults_to_fixed_and_renders() {
        assert_eq!(Config::default().daemon.tick_mode, TickMode::Fixed);
        let config = Config::from_toml_str("[daemon]\ntick_mode = \"event\"\n").unwrap();
        assert_eq!(config.daemon.tick_mode, TickMode::Event);
        assert_eq!(config.daemon.event_min_interval_secs, 0.001);
        let text = config.to_toml_string();
        assert!(text.contains("tick_mode = \"event\""), "{text}");
        assert_eq!(Config::from_toml_str(&text).unwrap(), config);
    }
}
