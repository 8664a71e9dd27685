//! The daemon's clocks.

use std::time::{SystemTime, UNIX_EPOCH};

/// `CLOCK_REALTIME` in ns since the Unix epoch (the clock senders stamp cues with).
pub fn realtime_ns() -> i64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| i64::try_from(d.as_nanos()).unwrap_or(i64::MAX))
}
