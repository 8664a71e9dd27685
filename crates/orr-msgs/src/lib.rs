//! The wire contract of `orr-daemon`: the payload types it exchanges over iceoryx2 shared memory,
//! the names of its services and the settings every peer should create them with.
//!
//! Every payload is `#[repr(C)]`, [`ZeroCopySend`], has an explicit, versioned iceoryx2 type name
//! (`"orr::Cue.v1"`, ...) and no implicit padding: every byte belongs to a named field, and the
//! unused ones are `_reserved*` fields that senders set to zero. The same layout is therefore
//! produced by a C compiler, by Python `ctypes` (the mirror in `orr.msgs`) and by Rust; [`layout`]
//! describes it and [`layout_json`] renders that description for people writing a peer in another
//! language. `docs/MESSAGES.md` is the long form of this contract.
//!
//! # Frames, units and clocks
//! - **Table frame**: origin at one corner of the 2.0 m x 1.0 m placement area, `x` along its
//!   width (0..2 m), `y` along its depth (0..1 m), `z` up, right-handed, metres.
//! - **Timestamps** (`stamp_ns`): `i64` nanoseconds since the Unix epoch on `CLOCK_REALTIME`, as
//!   the *sender* saw it when the measurement was taken (not when it was sent).
//!
//! # Services
//! All services live under a prefix (default `"orr"`, see [`Services`]):
//!
//! | service              | pattern        | payload            | user header   | writer          |
//! |----------------------|----------------|--------------------|---------------|-----------------|
//! | `<prefix>/objects`   | publish-subscribe + event | [`ObjectList`] | -     | perception      |
//! | `<prefix>/cues`      | publish-subscribe + event | [`Cue`]        | -     | perception      |
//! | `<prefix>/referents` | publish-subscribe | [`Referent`]    | -             | daemon          |
//! | `<prefix>/field`     | publish-subscribe | `[f32]` (slice) | [`FieldInfo`] | daemon          |
//! | `<prefix>/status`    | publish-subscribe | [`Status`]      | -             | daemon          |
//!
//! Publishers on an input service notify the event service **of the same name** after sending,
//! so that the daemon sleeps until there is work or a tick.
//!
//! # Example
//! ```
//! use orr_msgs::{Cue, MODALITY_POINTING, Object, ObjectList, Services};
//!
//! let services = Services::new("orr")?;
//! assert_eq!(services.cues(), "orr/cues");
//!
//! let cue = Cue::point(1_700_000_000_000_000_000, 0, MODALITY_POINTING, 1.2, 0.4)
//!     .with_variance(0.01)
//!     .with_confidence(0.9);
//! assert_eq!(cue.variance_m2(), Some(0.01));
//!
//! let list = ObjectList::from_objects(
//!     1_700_000_000_000_000_000,
//!     &[Object::new(7, 0.5, 0.5, 0.05).with_label("red cup")],
//! )?;
//! assert_eq!(list.objects()[0].label(), Ok("red cup"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Using the types with iceoryx2
//! ```no_run
//! use iceoryx2::prelude::*;
//! use orr_msgs::{CUES_SETTINGS, Cue, INPUT_EVENT_SETTINGS, MODALITY_GAZE, Services};
//!
//! let services = Services::default();
//! let node = NodeBuilder::new().create::<ipc::Service>()?;
//! let name = ServiceName::new(services.cues())?;
//! let cues = CUES_SETTINGS
//!     .apply(node.service_builder(&name).publish_subscribe::<Cue>())
//!     .open_or_create()?;
//! let event = INPUT_EVENT_SETTINGS
//!     .apply(node.service_builder(&name).event())
//!     .open_or_create()?;
//! let publisher = cues.publisher_builder().create()?;
//! let notifier = event.notifier_builder().create()?;
//!
//! publisher.send_copy(Cue::point(0, 0, MODALITY_GAZE, 1.0, 0.5))?;
//! notifier.notify()?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use core::fmt;
use core::mem::{align_of, offset_of, size_of};
use std::borrow::Cow;

use iceoryx2::prelude::ZeroCopySend;
use iceoryx2::service::builder::{event, publish_subscribe};

// ---------------------------------------------------------------------------------------------
// Constants
// ---------------------------------------------------------------------------------------------

/// Modality index of gaze cues in the paper preset (the daemon's configured modality 0).
pub const MODALITY_GAZE: u8 = 0;
/// Modality index of pointing cues in the paper preset (the daemon's configured modality 1).
pub const MODALITY_POINTING: u8 = 1;

/// [`Cue::kind`]: a hit point on the table; `origin[0]`, `origin[1]` hold x, y (m), `origin[2]` is 0.
pub const CUE_KIND_POINT: u8 = 0;
/// [`Cue::kind`]: a ray in the table frame, from `origin` (m) along `direction` (any length > 0).
pub const CUE_KIND_RAY: u8 = 1;

/// [`Cue::flags`] bit 0: [`Cue::variance_m2`] is given and overrides the modality's default.
pub const CUE_FLAG_VARIANCE: u8 = 1 << 0;
/// [`Cue::flags`] bit 1: [`Cue::confidence`] is given.
pub const CUE_FLAG_CONFIDENCE: u8 = 1 << 1;

/// [`Referent::state`]: no evidence for any object; the person is not referring to anything.
pub const STATE_IDLE: u8 = 0;
/// [`Referent::state`]: the field has a peak over an object (the candidate), not yet stable enough.
pub const STATE_TRACKING: u8 = 1;
/// [`Referent::state`]: an object has been recognised as the referent ([`Referent::object_id`]).
pub const STATE_RECOGNIZED: u8 = 2;

/// Capacity of [`ObjectList::objects`]; a longer list cannot be sent.
pub const MAX_OBJECTS: usize = 64;
/// Size in bytes of [`Object::label`] (UTF-8, NUL-padded, not necessarily NUL-terminated).
pub const LABEL_LEN: usize = 32;
/// Length of [`Status::rejected_by_reason`]: one counter per [`RejectReason`].
pub const REJECT_REASON_COUNT: usize = 17;

/// The lowercase name of a [`Referent::state`] value (`"idle"`, `"tracking"`, `"recognized"`),
/// or `None` for a value this version does not define.
#[must_use]
pub const fn state_name(state: u8) -> Option<&'static str> {
    match state {
        STATE_IDLE => Some("idle"),
        STATE_TRACKING => Some("tracking"),
        STATE_RECOGNIZED => Some("recognized"),
        _ => None,
    }
}

// ---------------------------------------------------------------------------------------------
// Cue
// ---------------------------------------------------------------------------------------------

/// One attention cue of one person: a gaze or pointing measurement, either as the point where it
/// hits the table or as a ray. Sent on `<prefix>/cues`. 80 bytes, alignment 8.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[type_name("orr::Cue.v1")]
pub struct Cue {
    /// Measurement time: ns since the Unix epoch, `CLOCK_REALTIME`, as the sender saw it.
    pub stamp_ns: i64,
    /// Person the cue belongs to, `0..max_persons` of the daemon's configuration.
    pub person_id: u32,
    /// Index into the daemon's configured modalities (paper preset: [`MODALITY_GAZE`],
    /// [`MODALITY_POINTING`]).
    pub modality: u8,
    /// [`CUE_KIND_POINT`] or [`CUE_KIND_RAY`].
    pub kind: u8,
    /// Bit set of [`CUE_FLAG_VARIANCE`] and [`CUE_FLAG_CONFIDENCE`]; other bits are reserved and
    /// must be zero.
    pub flags: u8,
    /// Reserved, must be zero.
    pub _reserved0: u8,
    /// Table frame, m. Point: `[x, y, 0]` of the hit point. Ray: the ray's origin (e.g. the eyes
    /// or the index fingertip).
    pub origin: [f64; 3],
    /// Table frame, unitless direction of the ray (need not be normalised, must not be zero).
    /// Unused for a point (send zeros).
    pub direction: [f64; 3],
    /// Variance of the hit point on the table, m^2, isotropic; overrides the modality's
    /// configured variance. Valid only if `flags & CUE_FLAG_VARIANCE`; must then be > 0.
    pub variance_m2: f64,
    /// Sender's confidence in the measurement, 0..=1, unitless. Valid only if
    /// `flags & CUE_FLAG_CONFIDENCE`.
    pub confidence: f32,
    /// Reserved, must be zero.
    pub _reserved1: [u8; 4],
}

impl Cue {
    /// The iceoryx2 type name; the same string as the `#[type_name]` of the derive.
    pub const TYPE_NAME: &'static str = "orr::Cue.v1";

    /// A hit point `(x_m, y_m)` on the table (table frame, m), without variance or confidence.
    #[must_use]
    pub const fn point(stamp_ns: i64, person_id: u32, modality: u8, x_m: f64, y_m: f64) -> Self {
        Self {
            stamp_ns,
            person_id,
            modality,
            kind: CUE_KIND_POINT,
            flags: 0,
            _reserved0: 0,
            origin: [x_m, y_m, 0.0],
            direction: [0.0; 3],
            variance_m2: 0.0,
            confidence: 0.0,
            _reserved1: [0; 4],
        }
    }

    /// A ray from `origin` (table frame, m) along `direction` (table frame, any non-zero length),
    /// without variance or confidence. The daemon intersects it with the table plane `z = 0`.
    #[must_use]
    pub const fn ray(stamp_ns: i64, person_id: u32, modality: u8, origin: [f64; 3], direction: [f64; 3]) -> Self {
        Self {
            stamp_ns,
            person_id,
            modality,
            kind: CUE_KIND_RAY,
            flags: 0,
            _reserved0: 0,
            origin,
            direction,
            variance_m2: 0.0,
            confidence: 0.0,
            _reserved1: [0; 4],
        }
    }

    /// Sets the variance override (m^2) and its flag.
    #[must_use]
    pub const fn with_variance(mut self, variance_m2: f64) -> Self {
        self.variance_m2 = variance_m2;
        self.flags |= CUE_FLAG_VARIANCE;
        self
    }

    /// Sets the confidence (0..=1) and its flag.
    #[must_use]
    pub const fn with_confidence(mut self, confidence: f32) -> Self {
        self.confidence = confidence;
        self.flags |= CUE_FLAG_CONFIDENCE;
        self
    }

    /// The variance override in m^2, if its flag is set.
    #[must_use]
    pub const fn variance_m2(&self) -> Option<f64> {
        if self.flags & CUE_FLAG_VARIANCE != 0 { Some(self.variance_m2) } else { None }
    }

    /// The confidence, if its flag is set.
    #[must_use]
    pub const fn confidence(&self) -> Option<f32> {
        if self.flags & CUE_FLAG_CONFIDENCE != 0 { Some(self.confidence) } else { None }
    }

    /// Checks the rules that need no geometry or clock (see `docs/MESSAGES.md`), in this order:
    /// [`UnknownKind`](RejectReason::UnknownKind), [`UnknownModality`](RejectReason::UnknownModality),
    /// [`PersonBeyondBound`](RejectReason::PersonBeyondBound), [`NonFinite`](RejectReason::NonFinite)
    /// (in any field that is used), [`ZeroDirection`](RejectReason::ZeroDirection) (rays),
    /// [`InvalidVariance`](RejectReason::InvalidVariance), [`InvalidConfidence`](RejectReason::InvalidConfidence).
    ///
    /// # Errors
    /// The first rule the cue breaks.
    pub fn validate(&self, limits: &Limits) -> Result<(), RejectReason> {
        if self.kind != CUE_KIND_POINT && self.kind != CUE_KIND_RAY {
            return Err(RejectReason::UnknownKind);
        }
        if self.modality >= limits.modalities {
            return Err(RejectReason::UnknownModality);
        }
        if self.person_id >= limits.max_persons {
            return Err(RejectReason::PersonBeyondBound);
        }
        let variance = self.variance_m2();
        let confidence = self.confidence();
        let ray = self.kind == CUE_KIND_RAY;
        let finite = self.origin.iter().all(|v| v.is_finite())
            && (!ray || self.direction.iter().all(|v| v.is_finite()))
            && variance.is_none_or(f64::is_finite)
            && confidence.is_none_or(f32::is_finite);
        if !finite {
            return Err(RejectReason::NonFinite);
        }
        if ray && self.direction.iter().all(|v| *v == 0.0) {
            return Err(RejectReason::ZeroDirection);
        }
        if variance.is_some_and(|v| v <= 0.0) {
            return Err(RejectReason::InvalidVariance);
        }
        if confidence.is_some_and(|c| !(0.0..=1.0).contains(&c)) {
            return Err(RejectReason::InvalidConfidence);
        }
        Ok(())
    }
}

/// The bounds the daemon's configuration puts on a [`Cue`], for [`Cue::validate`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Number of configured modalities; a cue's `modality` must be below it.
    pub modalities: u8,
    /// Number of persons tracked; a cue's `person_id` must be below it.
    pub max_persons: u32,
}

// ---------------------------------------------------------------------------------------------
// Objects
// ---------------------------------------------------------------------------------------------

/// One object on the table: an element of [`ObjectList`]. 64 bytes, alignment 8.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[type_name("orr::Object.v1")]
pub struct Object {
    /// Sender-chosen id, unique within one list and stable across lists for the same object.
    pub id: u32,
    /// Reserved, must be zero.
    pub _reserved0: [u8; 4],
    /// Centre of the footprint, table frame x, m.
    pub x_m: f64,
    /// Centre of the footprint, table frame y, m.
    pub y_m: f64,
    /// Radius of the (circular) footprint on the table, m, >= 0.
    pub radius_m: f64,
    /// Human-readable label, UTF-8, padded with NUL bytes; may use all 32 bytes without a NUL.
    pub label: [u8; LABEL_LEN],
}

impl Object {
    /// The iceoryx2 type name.
    pub const TYPE_NAME: &'static str = "orr::Object.v1";

    /// An object without a label.
    #[must_use]
    pub const fn new(id: u32, x_m: f64, y_m: f64, radius_m: f64) -> Self {
        Self { id, _reserved0: [0; 4], x_m, y_m, radius_m, label: [0; LABEL_LEN] }
    }

    /// Sets the label, see [`Object::set_label`].
    #[must_use]
    pub fn with_label(mut self, label: &str) -> Self {
        self.set_label(label);
        self
    }

    /// Sets the label to `label`, truncated to at most [`LABEL_LEN`] bytes at a char boundary,
    /// NUL-padded. Returns `true` if the whole label fit.
    pub fn set_label(&mut self, label: &str) -> bool {
        let mut end = label.len().min(LABEL_LEN);
        while !label.is_char_boundary(end) {
            end -= 1;
        }
        self.label = [0; LABEL_LEN];
        self.label[..end].copy_from_slice(&label.as_bytes()[..end]);
        end == label.len()
    }

    /// The label: the bytes up to the first NUL (or all 32).
    ///
    /// # Errors
    /// If a peer sent bytes that are not UTF-8.
    pub fn label(&self) -> Result<&str, core::str::Utf8Error> {
        core::str::from_utf8(self.label_bytes())
    }

    /// The label with invalid UTF-8 replaced by U+FFFD.
    #[must_use]
    pub fn label_lossy(&self) -> Cow<'_, str> {
        String::from_utf8_lossy(self.label_bytes())
    }

    fn label_bytes(&self) -> &[u8] {
        let end = self.label.iter().position(|b| *b == 0).unwrap_or(LABEL_LEN);
        &self.label[..end]
    }
}

/// The complete current list of objects on the table; every list replaces the previous one.
/// Sent on `<prefix>/objects` (history 1, so a late subscriber gets the current list).
/// 4112 bytes, alignment 8.
#[repr(C)]
#[derive(Clone, Copy, PartialEq, ZeroCopySend)]
#[type_name("orr::ObjectList.v1")]
pub struct ObjectList {
    /// Time the list was observed: ns since the Unix epoch, `CLOCK_REALTIME`, sender's clock.
    pub stamp_ns: i64,
    /// Number of valid entries at the start of `objects`, `0..=MAX_OBJECTS`.
    pub count: u32,
    /// Reserved, must be zero.
    pub _reserved0: [u8; 4],
    /// The objects; entries at and beyond `count` are ignored (send zeros).
    pub objects: [Object; MAX_OBJECTS],
}

/// Error: more objects than [`MAX_OBJECTS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CapacityError {
    /// The number of objects that was asked for.
    pub count: usize,
}

impl fmt::Display for CapacityError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} objects exceed the capacity of an object list (MAX_OBJECTS = {MAX_OBJECTS})", self.count)
    }
}

impl std::error::Error for CapacityError {}

impl ObjectList {
    /// The iceoryx2 type name.
    pub const TYPE_NAME: &'static str = "orr::ObjectList.v1";

    /// An empty list.
    #[must_use]
    pub const fn new(stamp_ns: i64) -> Self {
        Self { stamp_ns, count: 0, _reserved0: [0; 4], objects: [Object::new(0, 0.0, 0.0, 0.0); MAX_OBJECTS] }
    }

    /// A list holding `objects`.
    ///
    /// # Errors
    /// [`CapacityError`] if there are more than [`MAX_OBJECTS`].
    pub fn from_objects(stamp_ns: i64, objects: &[Object]) -> Result<Self, CapacityError> {
        if objects.len() > MAX_OBJECTS {
            return Err(CapacityError { count: objects.len() });
        }
        let mut list = Self::new(stamp_ns);
        list.objects[..objects.len()].copy_from_slice(objects);
        // Fits: objects.len() <= MAX_OBJECTS = 64.
        list.count = objects.len() as u32;
        Ok(list)
    }

    /// Appends one object.
    ///
    /// # Errors
    /// [`CapacityError`] if the list is full.
    pub fn push(&mut self, object: Object) -> Result<(), CapacityError> {
        let n = self.len();
        if n >= MAX_OBJECTS {
            return Err(CapacityError { count: n + 1 });
        }
        self.objects[n] = object;
        self.count = (n + 1) as u32;
        Ok(())
    }

    /// The valid objects. A `count` above [`MAX_OBJECTS`] (a malformed message) is clamped here;
    /// [`ObjectList::validate`] rejects it.
    #[must_use]
    pub fn objects(&self) -> &[Object] {
        &self.objects[..self.len()]
    }

    /// Iterates over the valid objects.
    pub fn iter(&self) -> core::slice::Iter<'_, Object> {
        self.objects().iter()
    }

    /// Number of valid objects (`count`, clamped to [`MAX_OBJECTS`]).
    #[must_use]
    pub fn len(&self) -> usize {
        (self.count as usize).min(MAX_OBJECTS)
    }

    /// `true` if there are no valid objects.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Checks, in this order: [`OverCapacity`](RejectReason::OverCapacity) (`count` above
    /// [`MAX_OBJECTS`]), [`NonFinite`](RejectReason::NonFinite) (a position or radius),
    /// [`NegativeRadius`](RejectReason::NegativeRadius), [`DuplicateId`](RejectReason::DuplicateId).
    ///
    /// # Errors
    /// The first rule the list breaks.
    pub fn validate(&self) -> Result<(), RejectReason> {
        if self.count as usize > MAX_OBJECTS {
            return Err(RejectReason::OverCapacity);
        }
        let objects = self.objects();
        if objects.iter().any(|o| !(o.x_m.is_finite() && o.y_m.is_finite() && o.radius_m.is_finite())) {
            return Err(RejectReason::NonFinite);
        }
        if objects.iter().any(|o| o.radius_m < 0.0) {
            return Err(RejectReason::NegativeRadius);
        }
        for (i, o) in objects.iter().enumerate() {
            if objects[i + 1..].iter().any(|p| p.id == o.id) {
                return Err(RejectReason::DuplicateId);
            }
        }
        Ok(())
    }
}

impl Default for ObjectList {
    fn default() -> Self {
        Self::new(0)
    }
}

impl fmt::Debug for ObjectList {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Only the valid entries: the zeroed tail would drown them.
        f.debug_struct("ObjectList")
            .field("stamp_ns", &self.stamp_ns)
            .field("count", &self.count)
            .field("objects", &self.objects())
            .finish_non_exhaustive()
    }
}

impl<'a> IntoIterator for &'a ObjectList {
    type Item = &'a Object;
    type IntoIter = core::slice::Iter<'a, Object>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

// ---------------------------------------------------------------------------------------------
// Referent
// ---------------------------------------------------------------------------------------------

/// The recogniser's report for one person at one tick. Published on `<prefix>/referents`, one per
/// configured person per tick. 72 bytes, alignment 8.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[type_name("orr::Referent.v1")]
pub struct Referent {
    /// Time of the tick: ns since the Unix epoch, `CLOCK_REALTIME`, the daemon's clock.
    pub stamp_ns: i64,
    /// Tick counter of the daemon, from 0 at its start, +1 per tick.
    pub tick: u64,
    /// The person this report is about.
    pub person_id: u32,
    /// [`STATE_IDLE`], [`STATE_TRACKING`] or [`STATE_RECOGNIZED`].
    pub state: u8,
    /// 1 if `object_id` is valid, else 0.
    pub has_object: u8,
    /// 1 if `candidate_id` is valid, else 0.
    pub has_candidate: u8,
    /// 1 if `runner_up_id` is valid, else 0.
    pub has_runner_up: u8,
    /// The recognised object ([`Object::id`]); valid if `has_object`.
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

impl Referent {
    /// The iceoryx2 type name.
    pub const TYPE_NAME: &'static str = "orr::Referent.v1";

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

// ---------------------------------------------------------------------------------------------
// Field
// ---------------------------------------------------------------------------------------------

/// The user header of `<prefix>/field`, whose payload is the field as a `[f32]` slice of
/// `rows * cols` activations, row-major: element `r * cols + c` is the cell whose centre is at
/// `(origin_x_m + (c + 0.5) * cell_size_m, origin_y_m + (r + 0.5) * cell_size_m)` in the table
/// frame (rows along y, columns along x). 48 bytes, alignment 8.
///
/// In iceoryx2 the user header is a second, fixed-size type of a publish-subscribe service:
/// `node.service_builder(&name).publish_subscribe::<[f32]>().user_header::<FieldInfo>()` on the
/// Rust side, `.publish_subscribe(iox2.Slice[ctypes.c_float]).user_header(FieldInfo)` in Python.
/// Its type name, size and alignment are part of the service's identity like the payload's; a
/// sender fills it through `sample.user_header_mut()`, a receiver reads `sample.user_header()`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[type_name("orr::FieldInfo.v1")]
pub struct FieldInfo {
    /// Time of the tick the field belongs to: ns since the Unix epoch, `CLOCK_REALTIME`, daemon.
    pub stamp_ns: i64,
    /// The daemon's tick counter (the same as [`Referent::tick`]).
    pub tick: u64,
    /// Number of rows (cells along y).
    pub rows: u32,
    /// Number of columns (cells along x).
    pub cols: u32,
    /// Edge length of a square cell, m.
    pub cell_size_m: f64,
    /// Table frame x of the grid's corner (the outer corner of cell (0, 0)), m.
    pub origin_x_m: f64,
    /// Table frame y of the grid's corner (the outer corner of cell (0, 0)), m.
    pub origin_y_m: f64,
}

impl FieldInfo {
    /// The iceoryx2 type name.
    pub const TYPE_NAME: &'static str = "orr::FieldInfo.v1";

    /// Number of `f32` elements the payload holds: `rows * cols`.
    #[must_use]
    pub const fn len(&self) -> usize {
        self.rows as usize * self.cols as usize
    }

    /// `true` if the grid has no cells.
    #[must_use]
    pub const fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

// ---------------------------------------------------------------------------------------------
// Status
// ---------------------------------------------------------------------------------------------

/// Why the daemon rejected an input message. The value indexes
/// [`Status::rejected_by_reason`]. A message is counted once, under the first rule it breaks.
#[repr(u8)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RejectReason {
    /// A used field is NaN or infinite.
    NonFinite = 0,
    /// A ray's direction is the zero vector.
    ZeroDirection = 1,
    /// A cue's modality is not one the daemon is configured with.
    UnknownModality = 2,
    /// A cue's kind is neither [`CUE_KIND_POINT`] nor [`CUE_KIND_RAY`].
    UnknownKind = 3,
    /// An object list's `count` exceeds [`MAX_OBJECTS`].
    OverCapacity = 4,
    /// An object has a negative footprint radius.
    NegativeRadius = 5,
    /// Two objects in one list share an id.
    DuplicateId = 6,
    /// A cue's person id is at or beyond the configured number of persons.
    PersonBeyondBound = 7,
    /// A ray is parallel to the table plane and never hits it.
    RayParallel = 8,
    /// A ray points away from the table (it would hit behind its origin).
    RayAway = 9,
    /// The hit point lies outside the placement area (plus the configured margin).
    OffTable = 10,
    /// The stamp is further ahead of the daemon's clock than the configured tolerance.
    StampInFuture = 11,
    /// The stamp is older than the last accepted message of the same source.
    StampBackwards = 12,
    /// The variance flag is set but the variance is not > 0.
    InvalidVariance = 13,
    /// The confidence flag is set but the confidence is outside 0..=1.
    InvalidConfidence = 14,
    /// Any other reason (see the daemon's log).
    Other = 15,
    /// The stamp is older than the daemon's clock by more than the cue timeout (usually a publisher that
    /// stamps with a monotonic clock instead of `CLOCK_REALTIME`).
    StampStale = 16,
}

impl RejectReason {
    /// All reasons, in the order of their values.
    pub const ALL: [Self; REJECT_REASON_COUNT] = [
        Self::NonFinite,
        Self::ZeroDirection,
        Self::UnknownModality,
        Self::UnknownKind,
        Self::OverCapacity,
        Self::NegativeRadius,
        Self::DuplicateId,
        Self::PersonBeyondBound,
        Self::RayParallel,
        Self::RayAway,
        Self::OffTable,
        Self::StampInFuture,
        Self::StampBackwards,
        Self::InvalidVariance,
        Self::InvalidConfidence,
        Self::Other,
        Self::StampStale,
    ];

    /// The snake_case name used in logs, the status JSON and the Python mirror.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::NonFinite => "non_finite",
            Self::ZeroDirection => "zero_direction",
            Self::UnknownModality => "unknown_modality",
            Self::UnknownKind => "unknown_kind",
            Self::OverCapacity => "over_capacity",
            Self::NegativeRadius => "negative_radius",
            Self::DuplicateId => "duplicate_id",
            Self::PersonBeyondBound => "person_beyond_bound",
            Self::RayParallel => "ray_parallel",
            Self::RayAway => "ray_away",
            Self::OffTable => "off_table",
            Self::StampInFuture => "stamp_in_future",
            Self::StampBackwards => "stamp_backwards",
            Self::InvalidVariance => "invalid_variance",
            Self::InvalidConfidence => "invalid_confidence",
            Self::Other => "other",
            Self::StampStale => "stamp_stale",
        }
    }

    /// The index into [`Status::rejected_by_reason`].
    #[must_use]
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The reason with this value, if there is one.
    #[must_use]
    pub fn from_u8(value: u8) -> Option<Self> {
        Self::ALL.get(usize::from(value)).copied()
    }

    /// The reason with this [`name`](Self::name), if there is one.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.name() == name)
    }
}

impl fmt::Display for RejectReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The daemon's counters, published on `<prefix>/status` (history 1) about once a second. All
/// counters count since the daemon started. 224 bytes, alignment 8.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ZeroCopySend)]
#[type_name("orr::Status.v2")]
pub struct Status {
    /// Time of publication: ns since the Unix epoch, `CLOCK_REALTIME`, the daemon's clock.
    pub stamp_ns: i64,
    /// Time since the daemon started, ns (monotonic clock).
    pub uptime_ns: u64,
    /// Cue messages received.
    pub received_cues: u64,
    /// Object list messages received.
    pub received_objects: u64,
    /// Cue messages accepted (received and not rejected).
    pub accepted_cues: u64,
    /// Object list messages accepted.
    pub accepted_objects: u64,
    /// Messages (cues and object lists) rejected, for any reason; the sum of `rejected_by_reason`.
    pub rejected_total: u64,
    /// Rejected messages per reason, indexed by [`RejectReason`] value.
    pub rejected_by_reason: [u64; REJECT_REASON_COUNT],
    /// Referent messages published.
    pub referents_published: u64,
    /// Field messages published.
    pub fields_published: u64,
    /// Recogniser ticks run.
    pub ticks: u64,
    /// Ticks that started late because the previous one overran its period.
    pub tick_overruns: u64,
}

impl Status {
    /// The iceoryx2 type name.
    pub const TYPE_NAME: &'static str = "orr::Status.v2";

    /// Number of messages rejected for `reason`.
    #[must_use]
    pub const fn rejected(&self, reason: RejectReason) -> u64 {
        self.rejected_by_reason[reason.index()]
    }

    /// Counts one rejection for `reason` (and in `rejected_total`), saturating.
    pub fn record_rejection(&mut self, reason: RejectReason) {
        let slot = &mut self.rejected_by_reason[reason.index()];
        *slot = slot.saturating_add(1);
        self.rejected_total = self.rejected_total.saturating_add(1);
    }
}

// ---------------------------------------------------------------------------------------------
// Services
// ---------------------------------------------------------------------------------------------

/// The default service prefix.
pub const DEFAULT_PREFIX: &str = "orr";

/// The names of the daemon's services under one prefix.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Services {
    prefix: String,
    objects: String,
    cues: String,
    referents: String,
    field: String,
    status: String,
}

/// Error: a service prefix that does not give valid iceoryx2 service names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PrefixError {
    /// The rejected prefix.
    pub prefix: String,
    /// Why it was rejected.
    pub reason: &'static str,
}

impl fmt::Display for PrefixError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid service prefix {:?}: {}", self.prefix, self.reason)
    }
}

impl std::error::Error for PrefixError {}

impl Services {
    /// The names under `prefix` (e.g. `"orr"`, `"lab/robot1"`).
    ///
    /// # Errors
    /// [`PrefixError`] if the prefix is empty, ends with `/`, or the names it gives are not valid
    /// iceoryx2 service names (too long, reserved `iox2://` prefix).
    pub fn new(prefix: &str) -> Result<Self, PrefixError> {
        let error = |reason| PrefixError { prefix: prefix.to_owned(), reason };
        if prefix.is_empty() {
            return Err(error("it is empty"));
        }
        if prefix.ends_with('/') {
            return Err(error("it ends with '/'"));
        }
        let name = |suffix: &str| format!("{prefix}/{suffix}");
        let services = Self {
            prefix: prefix.to_owned(),
            objects: name("objects"),
            cues: name("cues"),
            referents: name("referents"),
            field: name("field"),
            status: name("status"),
        };
        // "referents" is the longest suffix: if it is valid, all are.
        iceoryx2::prelude::ServiceName::new(&services.referents)
            .map_err(|_| error("it does not give a valid iceoryx2 service name"))?;
        Ok(services)
    }

    /// The prefix.
    #[must_use]
    pub fn prefix(&self) -> &str {
        &self.prefix
    }

    /// `<prefix>/objects`: publish-subscribe of [`ObjectList`], paired with an event service of
    /// the same name.
    #[must_use]
    pub fn objects(&self) -> &str {
        &self.objects
    }

    /// `<prefix>/cues`: publish-subscribe of [`Cue`], paired with an event service of the same
    /// name.
    #[must_use]
    pub fn cues(&self) -> &str {
        &self.cues
    }

    /// `<prefix>/referents`: publish-subscribe of [`Referent`].
    #[must_use]
    pub fn referents(&self) -> &str {
        &self.referents
    }

    /// `<prefix>/field`: publish-subscribe of `[f32]` with user header [`FieldInfo`].
    #[must_use]
    pub fn field(&self) -> &str {
        &self.field
    }

    /// `<prefix>/status`: publish-subscribe of [`Status`].
    #[must_use]
    pub fn status(&self) -> &str {
        &self.status
    }

    /// The event service a publisher on [`objects`](Self::objects) notifies after sending
    /// (the same name, event messaging pattern).
    #[must_use]
    pub fn objects_event(&self) -> &str {
        &self.objects
    }

    /// The event service a publisher on [`cues`](Self::cues) notifies after sending.
    #[must_use]
    pub fn cues_event(&self) -> &str {
        &self.cues
    }
}

impl Default for Services {
    fn default() -> Self {
        let name = |suffix: &str| format!("{DEFAULT_PREFIX}/{suffix}");
        Self {
            prefix: DEFAULT_PREFIX.to_owned(),
            objects: name("objects"),
            cues: name("cues"),
            referents: name("referents"),
            field: name("field"),
            status: name("status"),
        }
    }
}

/// Settings for a publish-subscribe service. Every peer, the daemon included, opens its services
/// with `open_or_create` and exactly these settings: whoever comes first creates the service with
/// them, and an open that asks for more than the existing service supports fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PubSubSettings {
    /// `max_publishers`: how many publishers may exist at once.
    pub max_publishers: usize,
    /// `max_subscribers`: how many subscribers may exist at once.
    pub max_subscribers: usize,
    /// `max_nodes`: how many nodes (processes) may open the service.
    pub max_nodes: usize,
    /// `subscriber_max_buffer_size`: samples a subscriber can hold before the oldest is
    /// overwritten (safe overflow, the iceoryx2 default, stays on: a slow reader never blocks a
    /// writer).
    pub subscriber_max_buffer_size: usize,
    /// `history_size`: samples a new subscriber receives from before it connected.
    pub history_size: usize,
}

impl PubSubSettings {
    /// Applies the settings to an iceoryx2 publish-subscribe service builder.
    pub fn apply<P, H, S>(&self, builder: publish_subscribe::Builder<P, H, S>) -> publish_subscribe::Builder<P, H, S>
    where
        P: fmt::Debug + iceoryx2::prelude::IceoryxSend + ?Sized,
        H: fmt::Debug + ZeroCopySend,
        S: iceoryx2::service::Service,
    {
        builder
            .max_publishers(self.max_publishers)
            .max_subscribers(self.max_subscribers)
            .max_nodes(self.max_nodes)
            .subscriber_max_buffer_size(self.subscriber_max_buffer_size)
            .history_size(self.history_size)
    }
}

/// Settings for an event service (the pairing of an input service).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EventSettings {
    /// `max_notifiers`: one per publisher of the paired service.
    pub max_notifiers: usize,
    /// `max_listeners`: the daemon, plus room for tools.
    pub max_listeners: usize,
    /// `max_nodes`: how many nodes may open the service.
    pub max_nodes: usize,
}

impl EventSettings {
    /// Applies the settings to an iceoryx2 event service builder.
    pub fn apply<S: iceoryx2::service::Service>(&self, builder: event::Builder<S>) -> event::Builder<S> {
        builder.max_notifiers(self.max_notifiers).max_listeners(self.max_listeners).max_nodes(self.max_nodes)
    }
}

/// Publishers per service: many perception processes feed one daemon.
pub const MAX_PUBLISHERS: usize = 16;
/// Subscribers per service.
pub const MAX_SUBSCRIBERS: usize = 16;
/// Nodes per service: every publisher and subscriber may live in a process of its own.
pub const MAX_NODES: usize = 36;

/// `<prefix>/cues`: a deep buffer, since several persons and modalities send at camera rate
/// while the daemon drains once per tick (100 ms); no history (old cues are stale).
pub const CUES_SETTINGS: PubSubSettings = PubSubSettings {
    max_publishers: MAX_PUBLISHERS,
    max_subscribers: MAX_SUBSCRIBERS,
    max_nodes: MAX_NODES,
    subscriber_max_buffer_size: 256,
    history_size: 0,
};

/// `<prefix>/objects`: each list replaces the last, so a short buffer; history 1 so that a daemon
/// started late gets the current list.
pub const OBJECTS_SETTINGS: PubSubSettings = PubSubSettings {
    max_publishers: MAX_PUBLISHERS,
    max_subscribers: MAX_SUBSCRIBERS,
    max_nodes: MAX_NODES,
    subscriber_max_buffer_size: 4,
    history_size: 1,
};

/// `<prefix>/referents`: one sample per person per tick; the buffer holds several ticks for
/// several persons.
pub const REFERENTS_SETTINGS: PubSubSettings = PubSubSettings {
    max_publishers: MAX_PUBLISHERS,
    max_subscribers: MAX_SUBSCRIBERS,
    max_nodes: MAX_NODES,
    subscriber_max_buffer_size: 64,
    history_size: 0,
};

/// `<prefix>/field`: large samples at a low rate, only the latest matters; history 1.
pub const FIELD_SETTINGS: PubSubSettings = PubSubSettings {
    max_publishers: MAX_PUBLISHERS,
    max_subscribers: MAX_SUBSCRIBERS,
    max_nodes: MAX_NODES,
    subscriber_max_buffer_size: 2,
    history_size: 1,
};

/// `<prefix>/status`: history 1, so a tool started at any time sees the current counters.
pub const STATUS_SETTINGS: PubSubSettings = PubSubSettings {
    max_publishers: MAX_PUBLISHERS,
    max_subscribers: MAX_SUBSCRIBERS,
    max_nodes: MAX_NODES,
    subscriber_max_buffer_size: 4,
    history_size: 1,
};

/// The event services paired with `<prefix>/cues` and `<prefix>/objects`.
pub const INPUT_EVENT_SETTINGS: EventSettings =
    EventSettings { max_notifiers: MAX_PUBLISHERS, max_listeners: MAX_SUBSCRIBERS, max_nodes: MAX_NODES };

// ---------------------------------------------------------------------------------------------
// Layout description
// ---------------------------------------------------------------------------------------------

/// One field of a wire type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldLayout {
    /// Field name, as in Rust, C and Python.
    pub name: &'static str,
    /// Element type and array length: `i64`, `u32`, `f64[3]`, `u8[32]`, `Object[64]`, ...
    pub ty: &'static str,
    /// Offset from the start of the type, bytes.
    pub offset: usize,
    /// Size, bytes.
    pub size: usize,
}

/// The memory layout of one wire type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TypeLayout {
    /// Rust (and Python, C) type name: `Cue`.
    pub name: &'static str,
    /// The iceoryx2 type name: `orr::Cue.v1`.
    pub type_name: &'static str,
    /// Size, bytes.
    pub size: usize,
    /// Alignment, bytes.
    pub align: usize,
    /// The fields in memory order; they cover every byte exactly once.
    pub fields: &'static [FieldLayout],
}

/// Describes one field; checks at compile time that `$ty` is the field's type.
macro_rules! field {
    ($t:ty, $f:ident: $ft:ty, $desc:literal) => {{
        #[allow(dead_code)]
        fn type_check(v: &$t) -> &$ft {
            &v.$f
        }
        FieldLayout { name: stringify!($f), ty: $desc, offset: offset_of!($t, $f), size: size_of::<$ft>() }
    }};
}

macro_rules! type_layout {
    ($t:ident, [$($field:expr),* $(,)?]) => {
        TypeLayout {
            name: stringify!($t),
            type_name: $t::TYPE_NAME,
            size: size_of::<$t>(),
            align: align_of::<$t>(),
            fields: &[$($field),*],
        }
    };
}

static LAYOUT: [TypeLayout; 6] = [
    type_layout!(
        Cue,
        [
            field!(Cue, stamp_ns: i64, "i64"),
            field!(Cue, person_id: u32, "u32"),
            field!(Cue, modality: u8, "u8"),
            field!(Cue, kind: u8, "u8"),
            field!(Cue, flags: u8, "u8"),
            field!(Cue, _reserved0: u8, "u8"),
            field!(Cue, origin: [f64; 3], "f64[3]"),
            field!(Cue, direction: [f64; 3], "f64[3]"),
            field!(Cue, variance_m2: f64, "f64"),
            field!(Cue, confidence: f32, "f32"),
            field!(Cue, _reserved1: [u8; 4], "u8[4]"),
        ]
    ),
    type_layout!(
        Object,
        [
            field!(Object, id: u32, "u32"),
            field!(Object, _reserved0: [u8; 4], "u8[4]"),
            field!(Object, x_m: f64, "f64"),
            field!(Object, y_m: f64, "f64"),
            field!(Object, radius_m: f64, "f64"),
            field!(Object, label: [u8; LABEL_LEN], "u8[32]"),
        ]
    ),
    type_layout!(
        ObjectList,
        [
            field!(ObjectList, stamp_ns: i64, "i64"),
            field!(ObjectList, count: u32, "u32"),
            field!(ObjectList, _reserved0: [u8; 4], "u8[4]"),
            field!(ObjectList, objects: [Object; MAX_OBJECTS], "Object[64]"),
        ]
    ),
    type_layout!(
        Referent,
        [
            field!(Referent, stamp_ns: i64, "i64"),
            field!(Referent, tick: u64, "u64"),
            field!(Referent, person_id: u32, "u32"),
            field!(Referent, state: u8, "u8"),
            field!(Referent, has_object: u8, "u8"),
            field!(Referent, has_candidate: u8, "u8"),
            field!(Referent, has_runner_up: u8, "u8"),
            field!(Referent, object_id: u32, "u32"),
            field!(Referent, candidate_id: u32, "u32"),
            field!(Referent, streak: u32, "u32"),
            field!(Referent, confidence: f32, "f32"),
            field!(Referent, ambiguity: f32, "f32"),
            field!(Referent, runner_up_id: u32, "u32"),
            field!(Referent, peak_x_m: f64, "f64"),
            field!(Referent, peak_y_m: f64, "f64"),
            field!(Referent, peak_u: f32, "f32"),
            field!(Referent, _reserved0: [u8; 4], "u8[4]"),
        ]
    ),
    type_layout!(
        FieldInfo,
        [
            field!(FieldInfo, stamp_ns: i64, "i64"),
            field!(FieldInfo, tick: u64, "u64"),
            field!(FieldInfo, rows: u32, "u32"),
            field!(FieldInfo, cols: u32, "u32"),
            field!(FieldInfo, cell_size_m: f64, "f64"),
            field!(FieldInfo, origin_x_m: f64, "f64"),
            field!(FieldInfo, origin_y_m: f64, "f64"),
        ]
    ),
    type_layout!(
        Status,
        [
            field!(Status, stamp_ns: i64, "i64"),
            field!(Status, uptime_ns: u64, "u64"),
            field!(Status, received_cues: u64, "u64"),
            field!(Status, received_objects: u64, "u64"),
            field!(Status, accepted_cues: u64, "u64"),
            field!(Status, accepted_objects: u64, "u64"),
            field!(Status, rejected_total: u64, "u64"),
            field!(Status, rejected_by_reason: [u64; REJECT_REASON_COUNT], "u64[17]"),
            field!(Status, referents_published: u64, "u64"),
            field!(Status, fields_published: u64, "u64"),
            field!(Status, ticks: u64, "u64"),
            field!(Status, tick_overruns: u64, "u64"),
        ]
    ),
];

// The sizes are part of the contract; a change here is a new `.vN`.
const _: () = assert!(size_of::<Cue>() == 80);
const _: () = assert!(size_of::<Object>() == 64);
const _: () = assert!(size_of::<ObjectList>() == 4112);
const _: () = assert!(size_of::<Referent>() == 72);
const _: () = assert!(size_of::<FieldInfo>() == 48);
const _: () = assert!(size_of::<Status>() == 224);

/// The layout of every wire type: [`Cue`], [`Object`], [`ObjectList`], [`Referent`],
/// [`FieldInfo`], [`Status`].
#[must_use]
pub fn layout() -> &'static [TypeLayout] {
    &LAYOUT
}

/// [`layout`] as JSON, together with the constants and service settings a peer needs:
/// `{"types": [{"name", "type_name", "size", "align", "fields": [{"name", "type", "offset",
/// "size"}]}], "constants": {...}, "reject_reasons": [{"value", "name"}], "services": {...}}`.
#[must_use]
pub fn layout_json() -> String {
    let mut out = String::from("{\n  \"types\": [");
    for (i, t) in layout().iter().enumerate() {
        out.push_str(if i == 0 { "\n" } else { ",\n" });
        out.push_str(&format!(
            "    {{\"name\": {}, \"type_name\": {}, \"size\": {}, \"align\": {}, \"fields\": [",
            json_str(t.name),
            json_str(t.type_name),
            t.size,
            t.align
        ));
        for (j, f) in t.fields.iter().enumerate() {
            out.push_str(if j == 0 { "\n" } else { ",\n" });
            out.push_str(&format!(
                "      {{\"name\": {}, \"type\": {}, \"offset\": {}, \"size\": {}}}",
                json_str(f.name),
                json_str(f.ty),
                f.offset,
                f.size
            ));
        }
        out.push_str("\n    ]}");
    }
    out.push_str("\n  ],\n  \"constants\": {");
    let constants: [(&str, i64); 13] = [
        ("MODALITY_GAZE", MODALITY_GAZE.into()),
        ("MODALITY_POINTING", MODALITY_POINTING.into()),
        ("CUE_KIND_POINT", CUE_KIND_POINT.into()),
        ("CUE_KIND_RAY", CUE_KIND_RAY.into()),
        ("CUE_FLAG_VARIANCE", CUE_FLAG_VARIANCE.into()),
        ("CUE_FLAG_CONFIDENCE", CUE_FLAG_CONFIDENCE.into()),
        ("STATE_IDLE", STATE_IDLE.into()),
        ("STATE_TRACKING", STATE_TRACKING.into()),
        ("STATE_RECOGNIZED", STATE_RECOGNIZED.into()),
        ("MAX_OBJECTS", MAX_OBJECTS as i64),
        ("LABEL_LEN", LABEL_LEN as i64),
        ("REJECT_REASON_COUNT", REJECT_REASON_COUNT as i64),
        ("MAX_NODES", MAX_NODES as i64),
    ];
    for (i, (name, value)) in constants.iter().enumerate() {
        out.push_str(if i == 0 { "\n" } else { ",\n" });
        out.push_str(&format!("    {}: {value}", json_str(name)));
    }
    out.push_str("\n  },\n  \"reject_reasons\": [");
    for (i, r) in RejectReason::ALL.iter().enumerate() {
        out.push_str(if i == 0 { "\n" } else { ",\n" });
        out.push_str(&format!("    {{\"value\": {}, \"name\": {}}}", *r as u8, json_str(r.name())));
    }
    out.push_str("\n  ],\n  \"services\": {");
    let services = [
        ("objects", ObjectList::TYPE_NAME, "()", true, OBJECTS_SETTINGS),
        ("cues", Cue::TYPE_NAME, "()", true, CUES_SETTINGS),
        ("referents", Referent::TYPE_NAME, "()", false, REFERENTS_SETTINGS),
        ("field", "f32 (slice)", FieldInfo::TYPE_NAME, false, FIELD_SETTINGS),
        ("status", Status::TYPE_NAME, "()", false, STATUS_SETTINGS),
    ];
    for (i, (suffix, payload, header, paired, s)) in services.iter().enumerate() {
        out.push_str(if i == 0 { "\n" } else { ",\n" });
        out.push_str(&format!(
            "    {}: {{\"name\": {}, \"payload\": {}, \"user_header\": {}, \"paired_event\": {paired}, \
             \"max_publishers\": {}, \"max_subscribers\": {}, \"max_nodes\": {}, \
             \"subscriber_max_buffer_size\": {}, \"history_size\": {}}}",
            json_str(suffix),
            json_str(&format!("<prefix>/{suffix}")),
            json_str(payload),
            json_str(header),
            s.max_publishers,
            s.max_subscribers,
            s.max_nodes,
            s.subscriber_max_buffer_size,
            s.history_size
        ));
    }
    let e = INPUT_EVENT_SETTINGS;
    out.push_str(&format!(
        ",\n    \"input_events\": {{\"max_notifiers\": {}, \"max_listeners\": {}, \"max_nodes\": {}}}",
        e.max_notifiers, e.max_listeners, e.max_nodes
    ));
    out.push_str(&format!(",\n    \"default_prefix\": {}\n  }}\n}}\n", json_str(DEFAULT_PREFIX)));
    out
}

/// A JSON string literal.
fn json_str(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if u32::from(c) < 0x20 => out.push_str(&format!("\\u{:04x}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iceoryx_type_name<T: ZeroCopySend>() -> &'static str {
        // SAFETY: `type_name` is only unsafe to implement; reading it has no preconditions.
        unsafe { <T as ZeroCopySend>::type_name() }
    }

    #[test]
    fn type_names_match_the_derive_and_carry_a_version() {
        let names = [
            (iceoryx_type_name::<Cue>(), Cue::TYPE_NAME),
            (iceoryx_type_name::<Object>(), Object::TYPE_NAME),
            (iceoryx_type_name::<ObjectList>(), ObjectList::TYPE_NAME),
            (iceoryx_type_name::<Referent>(), Referent::TYPE_NAME),
            (iceoryx_type_name::<FieldInfo>(), FieldInfo::TYPE_NAME),
            (iceoryx_type_name::<Status>(), Status::TYPE_NAME),
        ];
        for (derived, constant) in names {
            assert_eq!(derived, constant);
            let (base, version) = constant.rsplit_once(".v").expect("a .vN suffix");
            assert!(base.starts_with("orr::"), "{constant}");
            assert!(version.parse::<u32>().is_ok_and(|v| v >= 1), "{constant}");
        }
        for t in layout() {
            assert!(t.type_name.starts_with(&format!("orr::{}.v", t.name)), "{}", t.type_name);
        }
    }

    #[test]
    fn sizes_are_multiples_of_eight() {
        for t in layout() {
            assert_eq!(t.size % 8, 0, "{}: {}", t.name, t.size);
            assert_eq!(t.align, 8, "{}", t.name);
        }
    }

    #[test]
    fn no_implicit_padding() {
        for t in layout() {
            let mut next = 0;
            for f in t.fields {
                assert_eq!(f.offset, next, "{}.{} leaves a gap", t.name, f.name);
                next = f.offset + f.size;
            }
            assert_eq!(next, t.size, "{}: trailing padding", t.name);
            let sum: usize = t.fields.iter().map(|f| f.size).sum();
            assert_eq!(sum, t.size, "{}", t.name);
        }
    }

    #[test]
    fn field_type_descriptions_match_sizes() {
        for t in layout() {
            for f in t.fields {
                let (elem, n) = match f.ty.split_once('[') {
                    Some((elem, rest)) => (elem, rest.trim_end_matches(']').parse().unwrap()),
                    None => (f.ty, 1usize),
                };
                let elem_size = match elem {
                    "u8" => 1,
                    "u32" | "f32" => 4,
                    "i64" | "u64" | "f64" => 8,
                    "Object" => size_of::<Object>(),
                    other => panic!("unknown element type {other}"),
                };
                assert_eq!(elem_size * n, f.size, "{}.{}", t.name, f.name);
            }
        }
    }

    #[test]
    fn label_round_trip() {
        let mut o = Object::new(1, 0.5, 0.5, 0.1);
        assert_eq!(o.label(), Ok(""));
        assert!(o.set_label("red cup"));
        assert_eq!(o.label(), Ok("red cup"));
        assert_eq!(&o.label[7..], &[0; 25]);

        // Exactly 32 bytes: no NUL terminator needed.
        let full = "abcdefghijklmnopqrstuvwxyz012345";
        assert!(o.set_label(full));
        assert_eq!(o.label(), Ok(full));

        // 'ä' is two bytes; 31 ASCII + 'ä' would be 33, so the 'ä' is dropped whole.
        let long = format!("{}ä", &full[..31]);
        assert!(!o.set_label(&long));
        assert_eq!(o.label(), Ok(&full[..31]));

        // A shorter label clears the old tail.
        assert!(o.set_label("mug"));
        assert_eq!(o.label(), Ok("mug"));
        assert_eq!(o.label[3], 0);
    }

    #[test]
    fn invalid_utf8_label_is_an_error_or_lossy() {
        let mut o = Object::new(1, 0.0, 0.0, 0.0);
        o.label[..3].copy_from_slice(&[b'a', 0xff, b'b']);
        assert!(o.label().is_err());
        assert_eq!(o.label_lossy(), "a\u{fffd}b");
    }

    #[test]
    fn over_capacity_is_an_error() {
        let objects: Vec<Object> = (0..=MAX_OBJECTS as u32).map(|id| Object::new(id, 0.0, 0.0, 0.0)).collect();
        let err = ObjectList::from_objects(0, &objects).unwrap_err();
        assert_eq!(err.count, MAX_OBJECTS + 1);
        assert!(err.to_string().contains("65"));
        assert!(err.to_string().contains("MAX_OBJECTS = 64"));

        let mut list = ObjectList::from_objects(5, &objects[..MAX_OBJECTS]).unwrap();
        assert_eq!(list.len(), MAX_OBJECTS);
        assert_eq!(list.push(objects[0]), Err(CapacityError { count: 65 }));
    }

    #[test]
    fn object_list_iterates_the_valid_objects() {
        let objects = [Object::new(3, 0.1, 0.2, 0.05).with_label("a"), Object::new(9, 1.1, 0.7, 0.03).with_label("b")];
        let mut list = ObjectList::from_objects(42, &objects).unwrap();
        assert_eq!(list.stamp_ns, 42);
        assert_eq!(list.count, 2);
        assert_eq!(list.objects(), &objects);
        let ids: Vec<u32> = list.iter().map(|o| o.id).collect();
        assert_eq!(ids, [3, 9]);
        list.push(Object::new(4, 0.0, 0.0, 0.0)).unwrap();
        assert_eq!((&list).into_iter().count(), 3);
        assert!(ObjectList::default().is_empty());
        // A malformed count is clamped by the accessors and rejected by validate.
        list.count = 1000;
        assert_eq!(list.len(), MAX_OBJECTS);
        assert_eq!(list.validate(), Err(RejectReason::OverCapacity));
    }

    #[test]
    fn object_list_validation() {
        let ok = ObjectList::from_objects(0, &[Object::new(1, 0.5, 0.5, 0.0)]).unwrap();
        assert_eq!(ok.validate(), Ok(()));
        let bad = |o: Object| ObjectList::from_objects(0, &[Object::new(1, 0.0, 0.0, 0.1), o]);
        assert_eq!(bad(Object::new(2, f64::NAN, 0.0, 0.1)).unwrap().validate(), Err(RejectReason::NonFinite));
        assert_eq!(bad(Object::new(2, 0.0, 0.0, -0.1)).unwrap().validate(), Err(RejectReason::NegativeRadius));
        assert_eq!(bad(Object::new(1, 1.0, 0.0, 0.1)).unwrap().validate(), Err(RejectReason::DuplicateId));
    }

    #[test]
    fn cue_constructors_and_validation() {
        let limits = Limits { modalities: 2, max_persons: 4 };
        let p = Cue::point(7, 1, MODALITY_POINTING, 1.5, 0.25);
        assert_eq!(p.kind, CUE_KIND_POINT);
        assert_eq!(p.origin, [1.5, 0.25, 0.0]);
        assert_eq!((p.variance_m2(), p.confidence()), (None, None));
        assert_eq!(p.validate(&limits), Ok(()));
        let p = p.with_variance(0.02).with_confidence(0.5);
        assert_eq!(p.flags, CUE_FLAG_VARIANCE | CUE_FLAG_CONFIDENCE);
        assert_eq!((p.variance_m2(), p.confidence()), (Some(0.02), Some(0.5)));

        let r = Cue::ray(7, 0, MODALITY_GAZE, [1.0, -0.3, 0.4], [0.0, 1.0, -1.0]);
        assert_eq!(r.kind, CUE_KIND_RAY);
        assert_eq!(r.validate(&limits), Ok(()));

        let reject = |c: Cue| c.validate(&limits).unwrap_err();
        assert_eq!(reject(Cue { kind: 2, ..r }), RejectReason::UnknownKind);
        assert_eq!(reject(Cue { modality: 2, ..r }), RejectReason::UnknownModality);
        assert_eq!(reject(Cue { person_id: 4, ..r }), RejectReason::PersonBeyondBound);
        assert_eq!(reject(Cue::ray(0, 0, 0, [0.0; 3], [0.0, f64::INFINITY, 0.0])), RejectReason::NonFinite);
        assert_eq!(reject(Cue::point(0, 0, 0, f64::NAN, 0.0)), RejectReason::NonFinite);
        assert_eq!(reject(p.with_variance(f64::NAN)), RejectReason::NonFinite);
        assert_eq!(reject(Cue::ray(0, 0, 0, [0.0; 3], [0.0; 3])), RejectReason::ZeroDirection);
        assert_eq!(reject(p.with_variance(0.0)), RejectReason::InvalidVariance);
        assert_eq!(reject(p.with_confidence(1.5)), RejectReason::InvalidConfidence);
        // An unused variance field is not looked at.
        let unused = Cue { variance_m2: f64::NAN, ..Cue::point(0, 0, 0, 0.0, 0.0) };
        assert_eq!(unused.validate(&limits), Ok(()));
    }

    #[test]
    fn referent_accessors() {
        let mut r = Referent {
            stamp_ns: 0,
            tick: 3,
            person_id: 0,
            state: STATE_RECOGNIZED,
            has_object: 1,
            has_candidate: 0,
            has_runner_up: 1,
            object_id: 5,
            candidate_id: 9,
            streak: 4,
            confidence: 0.9,
            ambiguity: 0.1,
            runner_up_id: 2,
            peak_x_m: 0.0,
            peak_y_m: 0.0,
            peak_u: 1.0,
            _reserved0: [0; 4],
        };
        assert_eq!(r.object(), Some(5));
        assert_eq!(r.candidate(), None);
        assert_eq!(r.runner_up(), Some(2));
        assert_eq!(r.state_name(), Some("recognized"));
        r.state = 9;
        assert_eq!(r.state_name(), None);
        assert_eq!(state_name(STATE_IDLE), Some("idle"));
        assert_eq!(state_name(STATE_TRACKING), Some("tracking"));
    }

    #[test]
    fn reject_reasons_are_dense_and_named() {
        for (i, r) in RejectReason::ALL.iter().enumerate() {
            assert_eq!(r.index(), i);
            assert_eq!(RejectReason::from_u8(i as u8), Some(*r));
            assert_eq!(RejectReason::from_name(r.name()), Some(*r));
        }
        assert_eq!(RejectReason::from_u8(REJECT_REASON_COUNT as u8), None);
        assert_eq!(RejectReason::from_name("nope"), None);
        let mut s = Status::default();
        s.record_rejection(RejectReason::RayAway);
        s.record_rejection(RejectReason::RayAway);
        assert_eq!(s.rejected(RejectReason::RayAway), 2);
        assert_eq!(s.rejected_total, 2);
    }

    #[test]
    fn service_names() {
        let s = Services::default();
        assert_eq!(s, Services::new(DEFAULT_PREFIX).unwrap());
        assert_eq!(
            [s.objects(), s.cues(), s.referents(), s.field(), s.status()],
            ["orr/objects", "orr/cues", "orr/referents", "orr/field", "orr/status"]
        );
        assert_eq!(s.cues_event(), s.cues());
        assert_eq!(s.objects_event(), s.objects());
        let s = Services::new("lab/robot-1").unwrap();
        assert_eq!(s.prefix(), "lab/robot-1");
        assert_eq!(s.status(), "lab/robot-1/status");
        assert!(Services::new("").is_err());
        assert!(Services::new("orr/").is_err());
        assert!(Services::new(&"x".repeat(1000)).is_err());
    }

    #[test]
    fn layout_json_is_valid_and_complete() {
        let v: serde_json::Value = serde_json::from_str(&layout_json()).unwrap();
        let types = v["types"].as_array().unwrap();
        assert_eq!(types.len(), layout().len());
        assert_eq!(types[0]["type_name"], "orr::Cue.v1");
        assert_eq!(types[0]["fields"][6]["name"], "origin");
        assert_eq!(types[0]["fields"][6]["offset"], 16);
        assert_eq!(v["constants"]["MAX_OBJECTS"], 64);
        assert_eq!(v["reject_reasons"][15]["name"], "other");
        assert_eq!(v["services"]["objects"]["history_size"], 1);
        assert_eq!(json_str("a\"b\\\n"), "\"a\\\"b\\\\\\u000a\"");
    }

    /// The settings and types work with a real (process-local) iceoryx2 service: a cue and an
    /// object list go through publish-subscribe, the event pairing wakes a listener, and the
    /// field service carries its user header.
    #[test]
    fn round_trip_through_iceoryx2() {
        use iceoryx2::port::update_connections::UpdateConnections;
        use iceoryx2::prelude::*;
        use std::time::Duration;

        let node = NodeBuilder::new().create::<local::Service>().unwrap();
        let services = Services::new("orr-msgs-unit-round-trip").unwrap();
        let cues_name = ServiceName::new(services.cues()).unwrap();
        let cues =
            CUES_SETTINGS.apply(node.service_builder(&cues_name).publish_subscribe::<Cue>()).open_or_create().unwrap();
        let cues_event = INPUT_EVENT_SETTINGS.apply(node.service_builder(&cues_name).event()).open_or_create().unwrap();
        let subscriber = cues.subscriber_builder().create().unwrap();
        let listener = cues_event.listener_builder().create().unwrap();
        let publisher = cues.publisher_builder().create().unwrap();
        let notifier = cues_event.notifier_builder().create().unwrap();

        let cue = Cue::ray(11, 1, MODALITY_GAZE, [1.0, -0.5, 0.4], [0.0, 1.0, -1.0]).with_confidence(0.75);
        publisher.send_copy(cue).unwrap();
        notifier.notify().unwrap();
        let mut woken = 0;
        listener.timed_wait(|_| woken += 1, Duration::from_secs(1)).unwrap();
        assert_eq!(woken, 1);
        let received = subscriber.receive().unwrap().unwrap();
        assert_eq!(*received, cue);

        let objects_name = ServiceName::new(services.objects()).unwrap();
        let objects = OBJECTS_SETTINGS
            .apply(node.service_builder(&objects_name).publish_subscribe::<ObjectList>())
            .open_or_create()
            .unwrap();
        let publisher = objects.publisher_builder().create().unwrap();
        let list = ObjectList::from_objects(12, &[Object::new(4, 0.5, 0.5, 0.05).with_label("cup")]).unwrap();
        publisher.send_copy(list).unwrap();
        // History 1: a subscriber that connects after the send still gets the list.
        let subscriber = objects.subscriber_builder().create().unwrap();
        publisher.update_connections().unwrap();
        let received = subscriber.receive().unwrap().unwrap();
        assert_eq!(received.objects()[0].label(), Ok("cup"));

        let field_name = ServiceName::new(services.field()).unwrap();
        let field = FIELD_SETTINGS
            .apply(node.service_builder(&field_name).publish_subscribe::<[f32]>().user_header::<FieldInfo>())
            .open_or_create()
            .unwrap();
        let info =
            FieldInfo { stamp_ns: 13, tick: 2, rows: 2, cols: 3, cell_size_m: 0.01, origin_x_m: 0.0, origin_y_m: 0.0 };
        let publisher = field.publisher_builder().initial_max_slice_len(info.len()).create().unwrap();
        let subscriber = field.subscriber_builder().create().unwrap();
        let mut sample = publisher.loan_slice_uninit(info.len()).unwrap();
        *sample.user_header_mut() = info;
        let sample = sample.write_from_fn(|i| i as f32);
        sample.send().unwrap();
        let received = subscriber.receive().unwrap().unwrap();
        assert_eq!(*received.user_header(), info);
        assert_eq!(&*received, &[0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    }
}
