//! [`Referent`]: the recogniser's report for one person, and its [`State`].

use iceoryx2::prelude::ZeroCopySend;

wire_enum! {
    /// The state of a person's reference, [`Referent::state`] on the wire.
    pub enum State {
        /// No evidence for any object; the person is not referring to anything.
        Idle = 0 => "idle",
        /// The field has a peak over an object (the candidate), not yet stable enough.
        Tracking = 1 => "tracking",
        /// An object has been recognised as the referent ([`Referent::object_id`]).
        Recognized = 2 => "recognized",
    }
}

/// The lowercase name of a [`Referent::state`] value (`"idle"`, `"tracking"`, `"recognized"`),
/// or `None` for a value this version does not define.
#[must_use]
pub const fn state_name(state: u8) -> Option<&'static str> {
    match State::from_u8(state) {
        Some(s) => Some(s.name()),
        None => None,
    }
}

wire_struct! {
    /// The recogniser's report for one person at one tick. Published on `<prefix>/referents`, one per
    /// configured person per tick. 72 bytes, alignment 8.
    #[derive(Debug, Clone, Copy, PartialEq, Default)]
    #[type_name("orr::Referent.v1")]
    pub struct Referent {
        /// Time of the tick: ns since the Unix epoch, `CLOCK_REALTIME`, the daemon's clock.
        pub stamp_ns: i64,
        /// Tick counter of the daemon, from 0 at its start, +1 per tick.
        pub tick: u64,
        /// The person this report is about.
        pub person_id: u32,
        /// [`STATE_IDLE`](crate::STATE_IDLE), [`STATE_TRACKING`](crate::STATE_TRACKING) or [`STATE_RECOGNIZED`](crate::STATE_RECOGNIZED).
        pub state: u8,
        /// 1 if `object_id` is valid, else 0.
        pub has_object: u8,
        /// 1 if `candidate_id` is valid, else 0.
        pub has_candidate: u8,
        /// 1 if `runner_up_id` is valid, else 0.
        pub has_runner_up: u8,
        /// The recognised object ([`Object::id`](crate::Object::id)); valid if `has_object`.
        pub object_id: u32,
        /// The object the field currently selects (may differ from `object_id` while a switch is
        /// being tracked); valid if `has_candidate`.
        pub candidate_id: u32,
        /// Number of consecutive ticks the candidate has been selected.
        pub streak: u32,
        /// Confidence in the candidate, 0..=1, unitless.
        pub confidence: f32,
        /// Ambiguity between candidate and runner-up, 0 (clear) ..=1 (tie), unitless.
        pub ambiguity: f32,
        /// The second-best object; valid if `has_runner_up`.
        pub runner_up_id: u32,
        /// Location of the field's maximum, table frame x, m.
        pub peak_x_m: f64,
        /// Location of the field's maximum, table frame y, m.
        pub peak_y_m: f64,
        /// Field activation at the maximum, unitless (the field's own units).
        pub peak_u: f32,
        /// Reserved, zero.
        pub _reserved0: [u8; 4],
    }
}

impl Referent {
    /// The recognised object's id, if any.
    #[must_use]
    pub const fn object(&self) -> Option<u32> {
        if self.has_object != 0 { Some(self.object_id) } else { None }
    }

    /// The currently selected object's id, if any.
    #[must_use]
    pub const fn candidate(&self) -> Option<u32> {
        if self.has_candidate != 0 { Some(self.candidate_id) } else { None }
    }

    /// The runner-up's id, if any.
    #[must_use]
    pub const fn runner_up(&self) -> Option<u32> {
        if self.has_runner_up != 0 { Some(self.runner_up_id) } else { None }
    }

    /// See [`state_name`].
    #[must_use]
    pub const fn state_name(&self) -> Option<&'static str> {
        state_name(self.state)
    }
}
