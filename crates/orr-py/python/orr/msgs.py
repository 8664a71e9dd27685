"""The orr-daemon wire contract as ``ctypes`` structures.

A pure-Python mirror of the Rust crate ``orr-msgs``: every payload the daemon exchanges over
iceoryx2 shared memory, with the same field order, types, sizes, alignments and iceoryx2 type
names (``type_name()``), so that the official ``iceoryx2`` wheel from PyPI can publish and
receive them. A test in ``crates/orr-msgs/tests/python_mirror.rs`` checks the agreement; the
contract itself is documented in ``docs/MESSAGES.md``.

Frames and units: the *table frame* has its origin at one corner of the 2.0 m x 1.0 m placement
area, x along its width, y along its depth, z up, metres. ``stamp_ns`` is nanoseconds since the
Unix epoch on ``CLOCK_REALTIME`` (``time.time_ns()``), as the sender saw it.

Example::

    import ctypes, time
    import iceoryx2 as iox2
    from orr import msgs

    node = iox2.NodeBuilder.new().create(iox2.ServiceType.Ipc)
    name = iox2.ServiceName.new(msgs.services().cues)
    service = msgs.CUES_SETTINGS.apply(
        node.service_builder(name).publish_subscribe(msgs.Cue)
    ).open_or_create()
    publisher = service.publisher_builder().create()
    publisher.send_copy(msgs.Cue.pointing_point(1.2, 0.4, stamp_ns=time.time_ns()))
"""

from __future__ import annotations

import ctypes
import enum
from typing import Any, Dict, Iterable, List, NamedTuple, Optional, Sequence, Tuple, Union

__all__ = [
    "CUE_FLAG_CONFIDENCE",
    "CUE_FLAG_VARIANCE",
    "CUE_KIND_POINT",
    "CUE_KIND_RAY",
    "CUES_SETTINGS",
    "Cue",
    "DEFAULT_PREFIX",
    "EventSettings",
    "FIELD_SETTINGS",
    "FieldInfo",
    "INPUT_EVENT_SETTINGS",
    "LABEL_LEN",
    "MAX_NODES",
    "MAX_OBJECTS",
    "MAX_PUBLISHERS",
    "MAX_SUBSCRIBERS",
    "MODALITY_GAZE",
    "MODALITY_POINTING",
    "OBJECTS_SETTINGS",
    "Object",
    "ObjectEntry",
    "ObjectList",
    "PubSubSettings",
    "REFERENTS_SETTINGS",
    "REJECT_REASON_COUNT",
    "REJECT_REASON_NAMES",
    "Referent",
    "RejectReason",
    "STATE_IDLE",
    "STATE_RECOGNIZED",
    "STATE_TRACKING",
    "STATUS_SETTINGS",
    "Services",
    "Status",
    "services",
    "state_name",
]

# --------------------------------------------------------------------------------------------
# Constants (the same values as in Rust)
# --------------------------------------------------------------------------------------------

MODALITY_GAZE: int = 0
"""Modality index of gaze cues in the paper preset."""
MODALITY_POINTING: int = 1
"""Modality index of pointing cues in the paper preset."""

CUE_KIND_POINT: int = 0
"""``Cue.kind``: a hit point on the table (``origin[0]``, ``origin[1]``; ``origin[2]`` = 0)."""
CUE_KIND_RAY: int = 1
"""``Cue.kind``: a ray from ``origin`` along ``direction`` in the table frame."""

CUE_FLAG_VARIANCE: int = 1 << 0
"""``Cue.flags`` bit 0: ``variance_m2`` is given."""
CUE_FLAG_CONFIDENCE: int = 1 << 1
"""``Cue.flags`` bit 1: ``confidence`` is given."""

STATE_IDLE: int = 0
"""``Referent.state``: not referring to anything."""
STATE_TRACKING: int = 1
"""``Referent.state``: a candidate is selected but not yet recognised."""
STATE_RECOGNIZED: int = 2
"""``Referent.state``: ``object_id`` is recognised as the referent."""

MAX_OBJECTS: int = 64
"""Capacity of ``ObjectList.objects``."""
LABEL_LEN: int = 32
"""Bytes in ``Object.label`` (UTF-8, NUL-padded)."""
REJECT_REASON_COUNT: int = 17
"""Length of ``Status.rejected_by_reason``."""

_STATE_NAMES = {STATE_IDLE: "idle", STATE_TRACKING: "tracking", STATE_RECOGNIZED: "recognized"}


def state_name(state: int) -> Optional[str]:
    """The name of a ``Referent.state`` value ("idle", "tracking", "recognized"), or None."""
    return _STATE_NAMES.get(state)


class RejectReason(enum.IntEnum):
    """Why the daemon rejected an input message; the value indexes ``Status.rejected_by_reason``."""

    NON_FINITE = 0
    """A used field is NaN or infinite."""
    ZERO_DIRECTION = 1
    """A ray's direction is the zero vector."""
    UNKNOWN_MODALITY = 2
    """The modality is not one the daemon is configured with."""
    UNKNOWN_KIND = 3
    """The kind is neither CUE_KIND_POINT nor CUE_KIND_RAY."""
    OVER_CAPACITY = 4
    """An object list's count exceeds MAX_OBJECTS."""
    NEGATIVE_RADIUS = 5
    """An object has a negative footprint radius."""
    DUPLICATE_ID = 6
    """Two objects in one list share an id."""
    PERSON_BEYOND_BOUND = 7
    """The person id is at or beyond the configured number of persons."""
    RAY_PARALLEL = 8
    """A ray is parallel to the table and never hits it."""
    RAY_AWAY = 9
    """A ray points away from the table."""
    OFF_TABLE = 10
    """The hit point lies outside the placement area (plus margin)."""
    STAMP_IN_FUTURE = 11
    """The stamp is too far ahead of the daemon's clock."""
    STAMP_BACKWARDS = 12
    """The stamp is older than the last accepted message of the same source."""
    INVALID_VARIANCE = 13
    """The variance flag is set but the variance is not > 0."""
    INVALID_CONFIDENCE = 14
    """The confidence flag is set but the confidence is outside 0..1."""
    OTHER = 15
    """Any other reason (see the daemon's log)."""
    STAMP_STALE = 16
    """The stamp is older than the daemon's clock by more than the cue timeout (a monotonic clock?)."""

    @property
    def reason_name(self) -> str:
        """The snake_case name used by the daemon: ``"non_finite"``, ``"ray_away"``, ..."""
        return self.name.lower()


REJECT_REASON_NAMES: Tuple[str, ...] = tuple(r.reason_name for r in RejectReason)
"""The reason names, indexed by value."""

REJECT_NON_FINITE = RejectReason.NON_FINITE
REJECT_ZERO_DIRECTION = RejectReason.ZERO_DIRECTION
REJECT_UNKNOWN_MODALITY = RejectReason.UNKNOWN_MODALITY
REJECT_UNKNOWN_KIND = RejectReason.UNKNOWN_KIND
REJECT_OVER_CAPACITY = RejectReason.OVER_CAPACITY
REJECT_NEGATIVE_RADIUS = RejectReason.NEGATIVE_RADIUS
REJECT_DUPLICATE_ID = RejectReason.DUPLICATE_ID
REJECT_PERSON_BEYOND_BOUND = RejectReason.PERSON_BEYOND_BOUND
REJECT_RAY_PARALLEL = RejectReason.RAY_PARALLEL
REJECT_RAY_AWAY = RejectReason.RAY_AWAY
REJECT_OFF_TABLE = RejectReason.OFF_TABLE
REJECT_STAMP_IN_FUTURE = RejectReason.STAMP_IN_FUTURE
REJECT_STAMP_BACKWARDS = RejectReason.STAMP_BACKWARDS
REJECT_INVALID_VARIANCE = RejectReason.INVALID_VARIANCE
REJECT_INVALID_CONFIDENCE = RejectReason.INVALID_CONFIDENCE
REJECT_OTHER = RejectReason.OTHER
REJECT_STAMP_STALE = RejectReason.STAMP_STALE
__all__ += [f"REJECT_{r.name}" for r in RejectReason]

Vec3 = Sequence[float]

# --------------------------------------------------------------------------------------------
# Cue
# --------------------------------------------------------------------------------------------


def _vec3(name: str, value: Vec3) -> "ctypes.Array[ctypes.c_double]":
    values = [float(v) for v in value]
    if len(values) != 3:
        raise ValueError(f"{name} must have 3 elements, got {len(values)}")
    return (ctypes.c_double * 3)(*values)


class Cue(ctypes.Structure):
    """One gaze or pointing cue of one person: a table hit point or a ray (80 bytes).

    Fields: ``stamp_ns`` (ns, Unix epoch, sender's CLOCK_REALTIME), ``person_id``,
    ``modality`` (index into the daemon's modalities), ``kind`` (CUE_KIND_*), ``flags``
    (CUE_FLAG_*), ``origin`` (table frame, m; a point is ``[x, y, 0]``), ``direction`` (table
    frame, non-zero, rays only), ``variance_m2`` (m^2, if CUE_FLAG_VARIANCE), ``confidence``
    (0..1, if CUE_FLAG_CONFIDENCE); ``_reserved*`` are zero.
    """

    _fields_ = [
        ("stamp_ns", ctypes.c_int64),
        ("person_id", ctypes.c_uint32),
        ("modality", ctypes.c_uint8),
        ("kind", ctypes.c_uint8),
        ("flags", ctypes.c_uint8),
        ("_reserved0", ctypes.c_uint8),
        ("origin", ctypes.c_double * 3),
        ("direction", ctypes.c_double * 3),
        ("variance_m2", ctypes.c_double),
        ("confidence", ctypes.c_float),
        ("_reserved1", ctypes.c_uint8 * 4),
    ]

    stamp_ns: int
    person_id: int
    modality: int
    kind: int
    flags: int
    variance_m2: float
    confidence: float

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name, the same as the Rust ``#[type_name]``."""
        return "orr::Cue.v1"

    @classmethod
    def point(
        cls,
        modality: int,
        x: float,
        y: float,
        *,
        stamp_ns: int,
        person_id: int = 0,
        variance: Optional[float] = None,
        confidence: Optional[float] = None,
    ) -> "Cue":
        """A hit point ``(x, y)`` on the table (table frame, m) for any modality."""
        cue = cls(
            stamp_ns=stamp_ns,
            person_id=person_id,
            modality=modality,
            kind=CUE_KIND_POINT,
            origin=_vec3("origin", (x, y, 0.0)),
        )
        return cue._set_optional(variance, confidence)

    @classmethod
    def ray(
        cls,
        modality: int,
        origin: Vec3,
        direction: Vec3,
        *,
        stamp_ns: int,
        person_id: int = 0,
        variance: Optional[float] = None,
        confidence: Optional[float] = None,
    ) -> "Cue":
        """A ray from ``origin`` (table frame, m) along ``direction`` for any modality."""
        cue = cls(
            stamp_ns=stamp_ns,
            person_id=person_id,
            modality=modality,
            kind=CUE_KIND_RAY,
            origin=_vec3("origin", origin),
            direction=_vec3("direction", direction),
        )
        return cue._set_optional(variance, confidence)

    @classmethod
    def gaze_point(
        cls,
        x: float,
        y: float,
        *,
        stamp_ns: int,
        person_id: int = 0,
        variance: Optional[float] = None,
        confidence: Optional[float] = None,
    ) -> "Cue":
        """Where the person's gaze hits the table, ``(x, y)`` in the table frame, m."""
        return cls.point(
            MODALITY_GAZE,
            x,
            y,
            stamp_ns=stamp_ns,
            person_id=person_id,
            variance=variance,
            confidence=confidence,
        )

    @classmethod
    def pointing_point(
        cls,
        x: float,
        y: float,
        *,
        stamp_ns: int,
        person_id: int = 0,
        variance: Optional[float] = None,
        confidence: Optional[float] = None,
    ) -> "Cue":
        """Where the person's pointing hits the table, ``(x, y)`` in the table frame, m."""
        return cls.point(
            MODALITY_POINTING,
            x,
            y,
            stamp_ns=stamp_ns,
            person_id=person_id,
            variance=variance,
            confidence=confidence,
        )

    @classmethod
    def gaze_ray(
        cls,
        origin: Vec3,
        direction: Vec3,
        *,
        stamp_ns: int,
        person_id: int = 0,
        variance: Optional[float] = None,
        confidence: Optional[float] = None,
    ) -> "Cue":
        """A gaze ray: from the eyes (``origin``, m) along ``direction``, table frame."""
        return cls.ray(
            MODALITY_GAZE,
            origin,
            direction,
            stamp_ns=stamp_ns,
            person_id=person_id,
            variance=variance,
            confidence=confidence,
        )

    @classmethod
    def pointing_ray(
        cls,
        origin: Vec3,
        direction: Vec3,
        *,
        stamp_ns: int,
        person_id: int = 0,
        variance: Optional[float] = None,
        confidence: Optional[float] = None,
    ) -> "Cue":
        """A pointing ray: from the hand (``origin``, m) along ``direction``, table frame."""
        return cls.ray(
            MODALITY_POINTING,
            origin,
            direction,
            stamp_ns=stamp_ns,
            person_id=person_id,
            variance=variance,
            confidence=confidence,
        )

    def _set_optional(self, variance: Optional[float], confidence: Optional[float]) -> "Cue":
        if variance is not None:
            self.variance_m2 = float(variance)
            self.flags |= CUE_FLAG_VARIANCE
        if confidence is not None:
            self.confidence = float(confidence)
            self.flags |= CUE_FLAG_CONFIDENCE
        return self

    @property
    def given_variance_m2(self) -> Optional[float]:
        """``variance_m2`` if its flag is set, else None."""
        return float(self.variance_m2) if self.flags & CUE_FLAG_VARIANCE else None

    @property
    def given_confidence(self) -> Optional[float]:
        """``confidence`` if its flag is set, else None."""
        return float(self.confidence) if self.flags & CUE_FLAG_CONFIDENCE else None

    def __repr__(self) -> str:
        kind = {CUE_KIND_POINT: "point", CUE_KIND_RAY: "ray"}.get(self.kind, str(self.kind))
        return (
            f"Cue(stamp_ns={self.stamp_ns}, person_id={self.person_id}, "
            f"modality={self.modality}, kind={kind}, origin={list(self.origin)}, "
            f"direction={list(self.direction)}, variance_m2={self.given_variance_m2}, "
            f"confidence={self.given_confidence})"
        )


# --------------------------------------------------------------------------------------------
# Objects
# --------------------------------------------------------------------------------------------


class Object(ctypes.Structure):
    """One object on the table (64 bytes).

    Fields: ``id``, ``x_m``, ``y_m`` (footprint centre, table frame, m), ``radius_m``
    (footprint radius, m, >= 0), ``label`` (32 bytes UTF-8, NUL-padded; use ``get_label`` /
    ``set_label``).
    """

    _fields_ = [
        ("id", ctypes.c_uint32),
        ("_reserved0", ctypes.c_uint8 * 4),
        ("x_m", ctypes.c_double),
        ("y_m", ctypes.c_double),
        ("radius_m", ctypes.c_double),
        ("label", ctypes.c_uint8 * LABEL_LEN),
    ]

    id: int
    x_m: float
    y_m: float
    radius_m: float

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name."""
        return "orr::Object.v1"

    def set_label(self, label: str) -> bool:
        """Sets the label, truncated to 32 bytes at a character boundary; True if it all fit."""
        data = label.encode("utf-8")
        cut = data[:LABEL_LEN].decode("utf-8", errors="ignore").encode("utf-8")
        ctypes.memset(ctypes.addressof(self.label), 0, LABEL_LEN)
        ctypes.memmove(ctypes.addressof(self.label), cut, len(cut))
        return len(cut) == len(data)

    def get_label(self) -> str:
        """The label (bytes up to the first NUL), invalid UTF-8 replaced by U+FFFD."""
        return bytes(self.label).split(b"\0", 1)[0].decode("utf-8", errors="replace")

    def __repr__(self) -> str:
        return (
            f"Object(id={self.id}, x_m={self.x_m}, y_m={self.y_m}, "
            f"radius_m={self.radius_m}, label={self.get_label()!r})"
        )


class ObjectEntry(NamedTuple):
    """One object as a tuple: what ``ObjectList.objects_list`` returns."""

    id: int
    x: float
    y: float
    radius: float
    label: str


ObjectSpec = Union[Tuple[int, float, float, float], Tuple[int, float, float, float, str], Object]


class ObjectList(ctypes.Structure):
    """The complete current list of objects (4112 bytes); each list replaces the last.

    Fields: ``stamp_ns`` (ns, Unix epoch, sender's CLOCK_REALTIME), ``count`` (valid entries,
    0..MAX_OBJECTS), ``objects`` (``Object * MAX_OBJECTS``; entries from ``count`` on are zero).
    """

    _fields_ = [
        ("stamp_ns", ctypes.c_int64),
        ("count", ctypes.c_uint32),
        ("_reserved0", ctypes.c_uint8 * 4),
        ("objects", Object * MAX_OBJECTS),
    ]

    stamp_ns: int
    count: int

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name."""
        return "orr::ObjectList.v1"

    @classmethod
    def from_objects(cls, objects: Iterable[ObjectSpec], *, stamp_ns: int) -> "ObjectList":
        """A list from ``(id, x, y, radius)`` or ``(id, x, y, radius, label)`` tuples (table frame,
        m) or ``Object`` instances.

        Raises ValueError if there are more than MAX_OBJECTS objects or a tuple has the wrong
        length.
        """
        items = list(objects)
        if len(items) > MAX_OBJECTS:
            raise ValueError(
                f"{len(items)} objects exceed the capacity of an object list "
                f"(MAX_OBJECTS = {MAX_OBJECTS})"
            )
        result = cls(stamp_ns=stamp_ns, count=len(items))
        for slot, item in zip(result.objects, items):
            if isinstance(item, Object):
                ctypes.pointer(slot)[0] = item
                continue
            if len(item) not in (4, 5):
                raise ValueError(
                    f"an object is (id, x, y, radius) or (id, x, y, radius, label), got {item!r}"
                )
            slot.id = int(item[0])
            slot.x_m = float(item[1])
            slot.y_m = float(item[2])
            slot.radius_m = float(item[3])
            if len(item) == 5:
                slot.set_label(str(item[4]))
        return result

    def valid_objects(self) -> List[Object]:
        """The valid entries (``count``, clamped to MAX_OBJECTS), as views into this list."""
        return list(self.objects[: min(int(self.count), MAX_OBJECTS)])

    def objects_list(self) -> List[ObjectEntry]:
        """The valid entries as ``(id, x, y, radius, label)`` tuples."""
        return [
            ObjectEntry(o.id, o.x_m, o.y_m, o.radius_m, o.get_label()) for o in self.valid_objects()
        ]

    def __len__(self) -> int:
        return min(int(self.count), MAX_OBJECTS)

    def __repr__(self) -> str:
        return f"ObjectList(stamp_ns={self.stamp_ns}, objects={self.valid_objects()!r})"


# --------------------------------------------------------------------------------------------
# Referent
# --------------------------------------------------------------------------------------------


class Referent(ctypes.Structure):
    """The recogniser's report for one person at one tick (72 bytes).

    Fields: ``stamp_ns`` (daemon's CLOCK_REALTIME, ns), ``tick``, ``person_id``, ``state``
    (STATE_*), ``has_object`` / ``has_candidate`` / ``has_runner_up`` (0/1), ``object_id``
    (recognised object), ``candidate_id`` (currently selected object), ``streak`` (ticks the
    candidate has been selected), ``confidence`` (0..1), ``ambiguity`` (0 clear..1 tie),
    ``runner_up_id``, ``peak_x_m`` / ``peak_y_m`` (field maximum, table frame, m), ``peak_u``
    (activation at the maximum).
    """

    _fields_ = [
        ("stamp_ns", ctypes.c_int64),
        ("tick", ctypes.c_uint64),
        ("person_id", ctypes.c_uint32),
        ("state", ctypes.c_uint8),
        ("has_object", ctypes.c_uint8),
        ("has_candidate", ctypes.c_uint8),
        ("has_runner_up", ctypes.c_uint8),
        ("object_id", ctypes.c_uint32),
        ("candidate_id", ctypes.c_uint32),
        ("streak", ctypes.c_uint32),
        ("confidence", ctypes.c_float),
        ("ambiguity", ctypes.c_float),
        ("runner_up_id", ctypes.c_uint32),
        ("peak_x_m", ctypes.c_double),
        ("peak_y_m", ctypes.c_double),
        ("peak_u", ctypes.c_float),
        ("_reserved0", ctypes.c_uint8 * 4),
    ]

    stamp_ns: int
    tick: int
    person_id: int
    state: int
    has_object: int
    has_candidate: int
    has_runner_up: int
    object_id: int
    candidate_id: int
    streak: int
    confidence: float
    ambiguity: float
    runner_up_id: int
    peak_x_m: float
    peak_y_m: float
    peak_u: float

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name."""
        return "orr::Referent.v1"

    @property
    def object(self) -> Optional[int]:
        """The recognised object's id, or None."""
        return int(self.object_id) if self.has_object else None

    @property
    def candidate(self) -> Optional[int]:
        """The currently selected object's id, or None."""
        return int(self.candidate_id) if self.has_candidate else None

    @property
    def runner_up(self) -> Optional[int]:
        """The second-best object's id, or None."""
        return int(self.runner_up_id) if self.has_runner_up else None

    @property
    def state_name(self) -> str:
        """ "idle", "tracking" or "recognized" (``"unknown(N)"`` for a value this version lacks)."""
        return state_name(self.state) or f"unknown({self.state})"

    def __repr__(self) -> str:
        return (
            f"Referent(tick={self.tick}, person_id={self.person_id}, state={self.state_name}, "
            f"object={self.object}, candidate={self.candidate}, streak={self.streak}, "
            f"confidence={self.confidence:.3f}, ambiguity={self.ambiguity:.3f}, "
            f"runner_up={self.runner_up}, peak=({self.peak_x_m:.3f}, {self.peak_y_m:.3f}, "
            f"{self.peak_u:.3f}))"
        )


# --------------------------------------------------------------------------------------------
# Field
# --------------------------------------------------------------------------------------------


class FieldInfo(ctypes.Structure):
    """The user header of ``<prefix>/field``, whose payload is ``iox2.Slice[ctypes.c_float]``
    of ``rows * cols`` activations, row-major (48 bytes).

    Element ``r * cols + c`` is the cell centred at
    ``(origin_x_m + (c + 0.5) * cell_size_m, origin_y_m + (r + 0.5) * cell_size_m)``, table frame.
    Open the service with ``.publish_subscribe(iox2.Slice[ctypes.c_float]).user_header(FieldInfo)``.
    """

    _fields_ = [
        ("stamp_ns", ctypes.c_int64),
        ("tick", ctypes.c_uint64),
        ("rows", ctypes.c_uint32),
        ("cols", ctypes.c_uint32),
        ("cell_size_m", ctypes.c_double),
        ("origin_x_m", ctypes.c_double),
        ("origin_y_m", ctypes.c_double),
    ]

    stamp_ns: int
    tick: int
    rows: int
    cols: int
    cell_size_m: float
    origin_x_m: float
    origin_y_m: float

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name."""
        return "orr::FieldInfo.v1"

    def __len__(self) -> int:
        return int(self.rows) * int(self.cols)


# --------------------------------------------------------------------------------------------
# Status
# --------------------------------------------------------------------------------------------


class Status(ctypes.Structure):
    """The daemon's counters since its start (224 bytes), published on ``<prefix>/status``."""

    _fields_ = [
        ("stamp_ns", ctypes.c_int64),
        ("uptime_ns", ctypes.c_uint64),
        ("received_cues", ctypes.c_uint64),
        ("received_objects", ctypes.c_uint64),
        ("accepted_cues", ctypes.c_uint64),
        ("accepted_objects", ctypes.c_uint64),
        ("rejected_total", ctypes.c_uint64),
        ("rejected_by_reason", ctypes.c_uint64 * REJECT_REASON_COUNT),
        ("referents_published", ctypes.c_uint64),
        ("fields_published", ctypes.c_uint64),
        ("ticks", ctypes.c_uint64),
        ("tick_overruns", ctypes.c_uint64),
    ]

    stamp_ns: int
    uptime_ns: int
    received_cues: int
    received_objects: int
    accepted_cues: int
    accepted_objects: int
    rejected_total: int
    referents_published: int
    fields_published: int
    ticks: int
    tick_overruns: int

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name."""
        return "orr::Status.v2"

    def rejected(self, reason: Union[str, int]) -> int:
        """Messages rejected for ``reason``: a name like ``"non_finite"`` or a RejectReason.

        Raises ValueError for an unknown reason.
        """
        if isinstance(reason, str):
            try:
                index = REJECT_REASON_NAMES.index(reason)
            except ValueError:
                raise ValueError(
                    f"unknown reject reason {reason!r}; known: {', '.join(REJECT_REASON_NAMES)}"
                ) from None
        else:
            index = int(RejectReason(reason))
        return int(self.rejected_by_reason[index])

    def rejected_dict(self) -> Dict[str, int]:
        """All per-reason counters by name."""
        return {name: int(n) for name, n in zip(REJECT_REASON_NAMES, self.rejected_by_reason)}


# --------------------------------------------------------------------------------------------
# Services and their settings
# --------------------------------------------------------------------------------------------

DEFAULT_PREFIX: str = "orr"
"""The default service prefix."""


class Services(NamedTuple):
    """The service names under one prefix. ``cues`` and ``objects`` are also the names of the
    event services their publishers notify after sending."""

    prefix: str
    objects: str
    cues: str
    referents: str
    field: str
    status: str


def services(prefix: str = DEFAULT_PREFIX) -> Services:
    """The daemon's service names under ``prefix``. Raises ValueError for an empty prefix or
    one ending in ``/``."""
    if not prefix:
        raise ValueError("the service prefix must not be empty")
    if prefix.endswith("/"):
        raise ValueError(f"the service prefix {prefix!r} must not end with '/'")
    return Services(
        prefix=prefix,
        objects=f"{prefix}/objects",
        cues=f"{prefix}/cues",
        referents=f"{prefix}/referents",
        field=f"{prefix}/field",
        status=f"{prefix}/status",
    )


class PubSubSettings(NamedTuple):
    """Publish-subscribe service settings; every peer opens with ``open_or_create`` and these."""

    max_publishers: int
    max_subscribers: int
    max_nodes: int
    subscriber_max_buffer_size: int
    history_size: int

    def apply(self, builder: Any) -> Any:
        """Applies the settings to an ``iceoryx2`` publish-subscribe service builder."""
        return (
            builder.max_publishers(self.max_publishers)
            .max_subscribers(self.max_subscribers)
            .max_nodes(self.max_nodes)
            .subscriber_max_buffer_size(self.subscriber_max_buffer_size)
            .history_size(self.history_size)
        )


class EventSettings(NamedTuple):
    """Event service settings for the pairing of an input service."""

    max_notifiers: int
    max_listeners: int
    max_nodes: int

    def apply(self, builder: Any) -> Any:
        """Applies the settings to an ``iceoryx2`` event service builder."""
        return (
            builder.max_notifiers(self.max_notifiers)
            .max_listeners(self.max_listeners)
            .max_nodes(self.max_nodes)
        )


MAX_PUBLISHERS: int = 16
"""Publishers per service."""
MAX_SUBSCRIBERS: int = 16
"""Subscribers per service."""
MAX_NODES: int = 36
"""Nodes (processes) per service."""

CUES_SETTINGS = PubSubSettings(MAX_PUBLISHERS, MAX_SUBSCRIBERS, MAX_NODES, 256, 0)
"""``<prefix>/cues``: deep buffer, no history."""
OBJECTS_SETTINGS = PubSubSettings(MAX_PUBLISHERS, MAX_SUBSCRIBERS, MAX_NODES, 4, 1)
"""``<prefix>/objects``: history 1, so a late daemon gets the current list."""
REFERENTS_SETTINGS = PubSubSettings(MAX_PUBLISHERS, MAX_SUBSCRIBERS, MAX_NODES, 64, 0)
"""``<prefix>/referents``: several ticks of several persons."""
FIELD_SETTINGS = PubSubSettings(MAX_PUBLISHERS, MAX_SUBSCRIBERS, MAX_NODES, 2, 1)
"""``<prefix>/field``: only the latest matters."""
STATUS_SETTINGS = PubSubSettings(MAX_PUBLISHERS, MAX_SUBSCRIBERS, MAX_NODES, 4, 1)
"""``<prefix>/status``: history 1."""
INPUT_EVENT_SETTINGS = EventSettings(MAX_PUBLISHERS, MAX_SUBSCRIBERS, MAX_NODES)
"""The event services paired with ``<prefix>/cues`` and ``<prefix>/objects``."""
