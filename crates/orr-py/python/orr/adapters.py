"""Perception outputs to rays in the table frame: pointing from COCO keypoints, gaze from head pose.

Pure Python and numpy. The results feed ``Recognizer.observe_pointing_ray`` / ``observe_gaze_ray``
(``rec.observe_pointing_ray(*ray)``) or the daemon's cues.

Frames
    *Camera frame*: OpenCV's, x right, y down, z forward out of the lens, metres.
    *Table frame*: origin at one corner of the placement area, x along its width, y along its depth,
    z up, metres; the surface is z = 0. ``Transform`` maps between them (``table_from_camera``).

Keypoints
    COCO-17 order, as OpenPifPaf reports them: 0 nose, 1 left eye, 2 right eye, 3 left ear, 4 right
    ear, 5 left shoulder, 6 right shoulder, 7 left elbow, 8 right elbow, 9 left wrist, 10 right wrist,
    11 left hip, 12 right hip, 13 left knee, 14 right knee, 15 left ankle, 16 right ankle. "Left" is
    the person's left. Mark a keypoint that was not detected with NaN.

Head pose
    HopeNet's convention (its ``draw_axis``): yaw = pitch = 0 looks straight into the camera (-z);
    positive yaw turns the face toward the image's left (-x), positive pitch tilts it up (-y); roll
    turns about the viewing axis and does not move the gaze. HopeNet outputs degrees, hence
    ``degrees=True`` by default.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from orr._orr import CueError, InvalidParameterError, NonFiniteError

__all__ = [
    "COCO_KEYPOINTS",
    "Ray",
    "Transform",
    "backproject",
    "gaze_ray_from_head_pose",
    "pointing_ray",
    "pointing_ray_from_depth",
]

COCO_KEYPOINTS: Tuple[str, ...] = (
    "nose",
    "left_eye",
    "right_eye",
    "left_ear",
    "right_ear",
    "left_shoulder",
    "right_shoulder",
    "left_elbow",
    "right_elbow",
    "left_wrist",
    "right_wrist",
    "left_hip",
    "right_hip",
    "left_knee",
    "right_knee",
    "left_ankle",
    "right_ankle",
)

# (shoulder, elbow, wrist) indices per arm.
_ARMS = {"left": (5, 7, 9), "right": (6, 8, 10)}

Vec3 = Tuple[float, float, float]

# Directions shorter than this count as zero, as in the core (orr_core::MIN_DIRECTION_NORM).
_MIN_NORM = 1e-9


def _vec3(name: str, value: npt.ArrayLike) -> npt.NDArray[np.float64]:
    v = np.asarray(value, dtype=np.float64)
    if v.shape != (3,):
        raise InvalidParameterError(f"{name} must have 3 components, got shape {v.shape}")
    if not np.all(np.isfinite(v)):
        raise NonFiniteError(f"{name} must be finite, got {v.tolist()}")
    return v


def _tuple3(v: npt.NDArray[np.float64]) -> Vec3:
    return (float(v[0]), float(v[1]), float(v[2]))


class Ray(NamedTuple):
    """A half-line ``origin + t * direction`` (t >= 0), metres; ``direction`` has unit length.

    A named tuple, so ``rec.observe_pointing_ray(*ray)`` passes origin and direction.
    """

    origin: Vec3
    direction: Vec3

    @staticmethod
    def new(origin: npt.ArrayLike, direction: npt.ArrayLike) -> "Ray":
        """A ray with its direction normalised; raises for non-finite values or a zero direction."""
        o, d = _vec3("origin", origin), _vec3("direction", direction)
        norm = float(np.linalg.norm(d))
        if norm < _MIN_NORM:
            raise CueError(f"ray direction must be non-zero, got length {norm:e}")
        return Ray(_tuple3(o), _tuple3(d / norm))

    def transformed(self, to_from_this: "Transform") -> "Ray":
        """The ray in another frame, e.g. ``ray.transformed(table_from_camera)``."""
        return Ray(
            _tuple3(to_from_this.apply_point(self.origin)),
            _tuple3(to_from_this.apply_direction(self.direction)),
        )

    def hit_table(self) -> Optional[Tuple[float, float]]:
        """Where the ray meets the plane z = 0 (in the ray's frame), or None if it runs parallel or away."""
        oz, dz = self.origin[2], self.direction[2]
        if abs(dz) < 1e-12:
            return None
        t = -oz / dz
        if t < 0:
            return None
        return (self.origin[0] + t * self.direction[0], self.origin[1] + t * self.direction[1])


class Transform:
    """A rigid transform ``p' = R p + t``, named for what it does: ``table_from_camera``.

    Build it from a 4x4 homogeneous matrix, from a rotation matrix and a translation, or from roll,
    pitch and yaw (``Transform.from_rpy``, the same convention as the recogniser config's
    ``table_from_camera``).
    """

    __slots__ = ("_r", "_t")

    def __init__(self, matrix: Optional[npt.ArrayLike] = None) -> None:
        m = np.eye(4) if matrix is None else np.asarray(matrix, dtype=np.float64)
        if m.shape != (4, 4):
            raise InvalidParameterError(f"transform matrix must be 4x4, got shape {m.shape}")
        if not np.all(np.isfinite(m)):
            raise NonFiniteError("transform matrix must be finite")
        if not np.allclose(m[3], [0.0, 0.0, 0.0, 1.0]):
            raise InvalidParameterError(f"last row of a rigid transform must be [0, 0, 0, 1], got {m[3].tolist()}")
        r = m[:3, :3]
        if not (np.allclose(r @ r.T, np.eye(3), atol=1e-6) and np.linalg.det(r) > 0):
            raise InvalidParameterError("rotation must be orthonormal with determinant +1")
        self._r = r.copy()
        self._t = m[:3, 3].copy()

    @staticmethod
    def from_rotation_translation(rotation: npt.ArrayLike, translation: npt.ArrayLike) -> "Transform":
        """From a 3x3 rotation matrix and a translation in metres."""
        r = np.asarray(rotation, dtype=np.float64)
        if r.shape != (3, 3):
            raise InvalidParameterError(f"rotation must be 3x3, got shape {r.shape}")
        m = np.eye(4)
        m[:3, :3] = r
        m[:3, 3] = _vec3("translation", translation)
        return Transform(m)

    @staticmethod
    def from_rpy(
        roll: float, pitch: float, yaw: float, translation: npt.ArrayLike, *, degrees: bool = False
    ) -> "Transform":
        """``R = Rz(yaw) Ry(pitch) Rx(roll)`` (radians unless ``degrees``), then the translation in metres."""
        if degrees:
            roll, pitch, yaw = (math.radians(a) for a in (roll, pitch, yaw))
        cr, sr, cp, sp, cy, sy = (
            math.cos(roll),
            math.sin(roll),
            math.cos(pitch),
            math.sin(pitch),
            math.cos(yaw),
            math.sin(yaw),
        )
        rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
        ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
        rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
        return Transform.from_rotation_translation(rz @ ry @ rx, translation)

    @property
    def matrix(self) -> npt.NDArray[np.float64]:
        """The 4x4 homogeneous matrix (a copy)."""
        m = np.eye(4)
        m[:3, :3] = self._r
        m[:3, 3] = self._t
        return m

    @property
    def rotation(self) -> npt.NDArray[np.float64]:
        """The 3x3 rotation (a copy)."""
        return self._r.copy()

    @property
    def translation(self) -> npt.NDArray[np.float64]:
        """The translation, metres (a copy)."""
        return self._t.copy()

    def apply_point(self, point: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """``R p + t``."""
        return self._r @ _vec3("point", point) + self._t

    def apply_direction(self, direction: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """``R d`` (directions do not translate)."""
        return self._r @ _vec3("direction", direction)

    def apply_ray(self, ray: Ray) -> Ray:
        """The ray in the target frame."""
        return ray.transformed(self)

    def inverse(self) -> "Transform":
        """``camera_from_table`` from ``table_from_camera``."""
        return Transform.from_rotation_translation(self._r.T, -self._r.T @ self._t)

    def __matmul__(self, other: "Transform") -> "Transform":
        """Composition: ``(a_from_b @ b_from_c)`` maps c to a."""
        return Transform(self.matrix @ other.matrix)

    def __repr__(self) -> str:
        return f"Transform(matrix={self.matrix.tolist()!r})"


def _arm_extension(k: npt.NDArray[np.float64], arm: str) -> float:
    """How straight an arm is: shoulder-to-wrist distance over upper arm plus forearm, 1 = fully extended."""
    s, e, w = (k[i] for i in _ARMS[arm])
    if not (np.all(np.isfinite(s)) and np.all(np.isfinite(e)) and np.all(np.isfinite(w))):
        return -math.inf
    bones = float(np.linalg.norm(e - s) + np.linalg.norm(w - e))
    return float(np.linalg.norm(w - s)) / bones if bones > 0 else -math.inf


def pointing_ray(keypoints: npt.ArrayLike, *, arm: str = "auto") -> Ray:
    """The paper's pointing ray (Sec. IV-C1) from 3-D COCO-17 keypoints: from the elbow through the wrist,
    starting at the wrist, in the keypoints' frame (usually the camera's: map with ``Transform``).

    ``keypoints`` is a ``(17, 3)`` array in metres (NaN for an undetected keypoint). ``arm`` is
    ``"left"``, ``"right"`` or ``"auto"``: the more extended arm (shoulder-to-wrist distance over the
    arm's length; an arm with a missing shoulder, elbow or wrist is not chosen).
    """
    k = np.asarray(keypoints, dtype=np.float64)
    if k.shape != (17, 3):
        raise InvalidParameterError(f"keypoints must have shape (17, 3) in COCO-17 order, got {k.shape}")
    if arm == "auto":
        arm = max(("right", "left"), key=lambda a: _arm_extension(k, a))
    elif arm not in _ARMS:
        raise InvalidParameterError(f"arm must be 'left', 'right' or 'auto', got {arm!r}")
    _, elbow, wrist = (k[i] for i in _ARMS[arm])
    for name, p in ((f"{arm} elbow", elbow), (f"{arm} wrist", wrist)):
        if not np.all(np.isfinite(p)):
            raise NonFiniteError(f"{name} keypoint must be finite, got {p.tolist()}")
    return Ray.new(wrist, wrist - elbow)


def backproject(
    u: float, v: float, depth_m: float, *, fx: float, fy: float, cx: float, cy: float
) -> npt.NDArray[np.float64]:
    """The camera-frame point (metres) seen at pixel ``(u, v)`` at depth ``depth_m`` (the z distance),
    pinhole model: ``x = (u - cx) z / fx``, ``y = (v - cy) z / fy``."""
    return np.array([(u - cx) * depth_m / fx, (v - cy) * depth_m / fy, depth_m])


def _depth_at(depth: npt.NDArray[np.float64], u: float, v: float, window: int) -> float:
    """Median of the valid (finite, > 0) depths in a ``(2 window + 1)^2`` patch around pixel ``(u, v)``."""
    rows, cols = depth.shape
    r, c = int(round(v)), int(round(u))
    patch = depth[max(r - window, 0) : min(r + window + 1, rows), max(c - window, 0) : min(c + window + 1, cols)]
    valid = patch[np.isfinite(patch) & (patch > 0)]
    if valid.size == 0:
        raise CueError(f"no valid depth within {window} px of pixel ({u:.1f}, {v:.1f})")
    return float(np.median(valid))


def pointing_ray_from_depth(
    keypoints: npt.ArrayLike,
    depth: npt.ArrayLike,
    *,
    fx: float,
    fy: float,
    cx: float,
    cy: float,
    arm: str = "auto",
    depth_scale: float = 1.0,
    window: int = 2,
) -> Ray:
    """The pointing ray from 2-D COCO-17 keypoints (pixels, ``(17, 2)``; a ``(17, 3)`` array with scores in
    the last column is accepted and the scores ignored) and a depth image aligned with the colour image.

    Each keypoint is lifted to 3-D with the median valid depth in a small window around it (depth
    images have holes at edges), times ``depth_scale`` (1.0 for metres, 0.001 for millimetres), and
    back-projected with the intrinsics. The result is in the camera frame; see ``pointing_ray``.
    """
    k = np.asarray(keypoints, dtype=np.float64)
    if k.ndim != 2 or k.shape[0] != 17 or k.shape[1] not in (2, 3):
        raise InvalidParameterError(f"keypoints must have shape (17, 2) in COCO-17 order, got {k.shape}")
    d = np.asarray(depth, dtype=np.float64)
    if d.ndim != 2:
        raise InvalidParameterError(f"depth must be a 2-D image, got shape {d.shape}")
    for name, value in (("fx", fx), ("fy", fy), ("depth_scale", depth_scale)):
        if not (math.isfinite(value) and value > 0):
            raise InvalidParameterError(f"{name} must be finite and > 0, got {value}")
    if window < 0:
        raise InvalidParameterError(f"window must be >= 0, got {window}")
    points = np.full((17, 3), np.nan)
    # Shoulders only serve the choice of arm; a chosen arm needs its elbow and wrist.
    needed = set(_ARMS["left"] + _ARMS["right"]) if arm == "auto" else set(_ARMS.get(arm, ())[1:])
    for i in sorted(needed):
        u, v = k[i, 0], k[i, 1]
        if not (math.isfinite(u) and math.isfinite(v)):
            continue
        try:
            z = _depth_at(d, u, v, window) * depth_scale
        except CueError:
            if arm != "auto":
                raise
            continue
        points[i] = backproject(u, v, z, fx=fx, fy=fy, cx=cx, cy=cy)
    return pointing_ray(points, arm=arm)


def gaze_ray_from_head_pose(
    head: Sequence[float],
    yaw: float,
    pitch: float,
    roll: float = 0.0,
    *,
    degrees: bool = True,
) -> Ray:
    """The gaze ray from a head position (camera frame, metres) and a head pose in HopeNet's convention.

    ``direction = (-sin yaw, -cos yaw sin pitch, -cos yaw cos pitch)`` in the camera frame: yaw = pitch
    = 0 looks into the camera; positive yaw toward the image's left, positive pitch up. Roll does not
    move the gaze. Angles in degrees (HopeNet's output) unless ``degrees=False``.
    """
    angles = (yaw, pitch, roll)
    if not all(math.isfinite(a) for a in angles):
        raise NonFiniteError(f"head pose must be finite, got yaw={yaw}, pitch={pitch}, roll={roll}")
    if degrees:
        yaw, pitch = math.radians(yaw), math.radians(pitch)
    direction = (-math.sin(yaw), -math.cos(yaw) * math.sin(pitch), -math.cos(yaw) * math.cos(pitch))
    return Ray.new(head, direction)
