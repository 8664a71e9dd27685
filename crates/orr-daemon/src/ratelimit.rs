//! Warnings about rejected input at a bounded rate: at most one per reason per period, with the number of
//! rejections suppressed since the last one.

use std::time::{Duration, Instant};

use orr_msgs::{REJECT_REASON_COUNT, RejectReason};

/// One slot per [`RejectReason`].
#[derive(Debug)]
pub struct RejectLog {
    period: Duration,
    last: [Option<Instant>; REJECT_REASON_COUNT],
    suppressed: [u64; REJECT_REASON_COUNT],
}

impl RejectLog {
    /// At most one warning per reason per `period`.
    pub fn new(period: Duration) -> Self {
        Self { period, last: [None; REJECT_REASON_COUNT], suppressed: [0; REJECT_REASON_COUNT] }
    }

    /// Logs the rejection unless one of the same reason was logged within the period.
    pub fn warn(&mut self, reason: RejectReason, detail: &str) {
        let i = reason.index();
        let now = Instant::now();
        if self.last[i].is_some_and(|t| now.duration_since(t) < self.period) {
            self.suppressed[i] += 1;
            return;
        }
        let suppressed = std::mem::take(&mut self.suppressed[i]);
        self.last[i] = Some(now);
        tracing::warn!(reason = reason.name(), suppressed, "rejected input: {detail}");
    }
}
