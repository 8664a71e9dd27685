"""Table calibration from four ArUco markers, and objects from further markers.

The markers are ``DICT_4X4_50``, ids 0-3, each of side ``s`` metres, lying flat inside the table's
corners, centred at ``(s/2, s/2)``, ``(W - s/2, s/2)``, ``(W - s/2, D - s/2)`` and ``(s/2, D - s/2)``
(table frame: x along the width ``W``, y along the depth ``D``, z up). Each reads upright seen from above
with x to the right and y away from the viewer, so OpenCV's corner order (the marker image's top-left,
top-right, bottom-right, bottom-left) is ``(cx - s/2, cy + s/2)``, ``(cx + s/2, cy + s/2)``,
``(cx + s/2, cy - s/2)``, ``(cx - s/2, cy - s/2)`` on the table. ``solvePnP`` (IPPE for a plane, then
Levenberg-Marquardt) on the 16 corners gives ``camera_from_table``; its inverse is the recogniser
config's ``table_from_camera``.

Markers with ids of 10 and above are objects: marker id = object id, placed where the line of sight
through the marker's centre meets the table.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

import orr
from orr.adapters import Ray, Transform
from orr.perception._deps import PerceptionError, cv2
from orr.perception.camera import Intrinsics

__all__ = [
    "CALIBRATION_IDS",
    "FIRST_OBJECT_ID",
    "MarkersMissingError",
    "TableCalibration",
    "calibrate_table",
    "detect_markers",
    "load_objects",
    "marker_corners_m",
    "objects_from_markers",
    "rpy_from_rotation",
]

CALIBRATION_IDS: Tuple[int, ...] = (0, 1, 2, 3)
FIRST_OBJECT_ID = 10

Markers = Dict[int, npt.NDArray[np.float64]]


class MarkersMissingError(PerceptionError):
    """Not all four calibration markers were found; ``missing`` names their ids."""

    def __init__(self, missing: Sequence[int], found: Sequence[int]) -> None:
        self.missing = tuple(missing)
        self.found = tuple(found)
        super().__init__(
            f"calibration markers missing: ids {', '.join(map(str, self.missing))} not found "
            f"(found: {', '.join(map(str, self.found)) or 'none'}); the four DICT_4X4_50 markers 0-3 must all be visible"
        )


def marker_corners_m(marker_id: int, marker_size_m: float, width_m: float, depth_m: float) -> npt.NDArray[np.float64]:
    """The four corners of calibration marker ``marker_id`` (0-3) in the table frame, OpenCV's corner order, ``(4, 3)``."""
    h = marker_size_m / 2.0
    centres = {0: (h, h), 1: (width_m - h, h), 2: (width_m - h, depth_m - h), 3: (h, depth_m - h)}
    if marker_id not in centres:
        raise ValueError(f"calibration marker ids are 0-3, got {marker_id}")
    cx, cy = centres[marker_id]
    return np.array([[cx - h, cy + h, 0.0], [cx + h, cy + h, 0.0], [cx + h, cy - h, 0.0], [cx - h, cy - h, 0.0]])


def _gray(image: npt.NDArray[Any]) -> npt.NDArray[Any]:
    img = np.asarray(image)
    if img.ndim == 2:
        return img
    if img.ndim == 3 and img.shape[2] in (3, 4):
        return np.asarray(cv2().cvtColor(img, cv2().COLOR_BGR2GRAY if img.shape[2] == 3 else cv2().COLOR_BGRA2GRAY))
    raise ValueError(f"image must be grey (H, W) or BGR (H, W, 3), got shape {img.shape}")


def detect_markers(image: npt.NDArray[Any]) -> Markers:
    """``DICT_4X4_50`` markers in a grey or BGR image: id to its four corners in pixels ``(4, 2)``, sub-pixel refined.

    A marker seen twice keeps its first detection.
    """
    cv = cv2()
    params = cv.aruco.DetectorParameters()
    params.cornerRefinementMethod = cv.aruco.CORNER_REFINE_SUBPIX
    detector = cv.aruco.ArucoDetector(cv.aruco.getPredefinedDictionary(cv.aruco.DICT_4X4_50), params)
    corners, ids, _ = detector.detectMarkers(_gray(image))
    found: Markers = {}
    if ids is not None:
        for c, i in zip(corners, ids.ravel()):
            found.setdefault(int(i), np.asarray(c, dtype=np.float64).reshape(4, 2))
    return found


def rpy_from_rotation(rotation: npt.ArrayLike) -> Tuple[float, float, float]:
    """Roll, pitch, yaw (radians) with ``R = Rz(yaw) Ry(pitch) Rx(roll)``, the config's convention."""
    r = np.asarray(rotation, dtype=np.float64)
    pitch = math.asin(max(-1.0, min(1.0, -r[2, 0])))
    if abs(r[2, 0]) < 1.0 - 1e-9:
        roll, yaw = math.atan2(r[2, 1], r[2, 2]), math.atan2(r[1, 0], r[0, 0])
    else:  # gimbal lock: yaw and roll turn about the same axis; put it all in yaw
        roll, yaw = 0.0, math.atan2(-r[0, 1], r[1, 1])
    return roll, pitch, yaw


@dataclass(frozen=True)
class TableCalibration:
    """The result of ``calibrate_table``."""

    table_from_camera: Transform
    reprojection_error_px: float
    """Root mean square distance between the detected corners and the reprojected model, pixels."""
    markers: Markers = field(repr=False)
    """All markers found in the image (calibration and object markers)."""

    def to_toml(self) -> str:
        """The ``[recognizer.table_from_camera]`` table of the recogniser config."""
        t = self.table_from_camera.translation
        rpy = rpy_from_rotation(self.table_from_camera.rotation)
        return (
            "# orr.perception calibrate: table_from_camera from ArUco markers 0-3, "
            f"reprojection error {self.reprojection_error_px:.3f} px RMS\n"
            "[recognizer.table_from_camera]\n"
            f"translation_m = [{t[0]:.6f}, {t[1]:.6f}, {t[2]:.6f}]\n"
            f"rotation_rpy_rad = [{rpy[0]:.6f}, {rpy[1]:.6f}, {rpy[2]:.6f}]\n"
        )


def _check_size(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be finite and > 0 metres, got {value}")


def calibrate_table(
    image: npt.NDArray[Any], camera: Intrinsics, *, marker_size_m: float, width_m: float, depth_m: float
) -> TableCalibration:
    """``table_from_camera`` from the four calibration markers in one image.

    Raises ``MarkersMissingError`` naming the ids not found, ``ValueError`` for bad sizes.
    """
    _check_size("marker size", marker_size_m)
    _check_size("table width", width_m)
    _check_size("table depth", depth_m)
    if 2 * marker_size_m > min(width_m, depth_m):
        raise ValueError(
            f"two markers of {marker_size_m} m must fit along the table's sides, got a {width_m} x {depth_m} m table"
        )
    markers = detect_markers(image)
    missing = [i for i in CALIBRATION_IDS if i not in markers]
    if missing:
        raise MarkersMissingError(missing, sorted(markers))
    obj = np.concatenate([marker_corners_m(i, marker_size_m, width_m, depth_m) for i in CALIBRATION_IDS])
    img = np.concatenate([markers[i] for i in CALIBRATION_IDS])
    cv = cv2()
    k, dist = camera.matrix, camera.dist_coeffs
    ok, rvec, tvec = cv.solvePnP(obj, img, k, dist, flags=cv.SOLVEPNP_IPPE)
    if not ok:
        raise PerceptionError("solvePnP found no camera pose for the calibration markers")
    rvec, tvec = cv.solvePnPRefineLM(obj, img, k, dist, rvec, tvec)
    projected, _ = cv.projectPoints(obj, rvec, tvec, k, dist)
    error = float(np.sqrt(np.mean(np.sum((projected.reshape(-1, 2) - img) ** 2, axis=1))))
    rotation, _ = cv.Rodrigues(rvec)
    camera_from_table = Transform.from_rotation_translation(rotation, tvec.ravel())
    return TableCalibration(camera_from_table.inverse(), error, markers)


def _centre_px(corners: npt.NDArray[np.float64]) -> Tuple[float, float]:
    """The image of a square's centre: where its diagonals cross (the mean of the corners is not, in perspective)."""
    h = np.column_stack([corners, np.ones(4)])
    c = np.cross(np.cross(h[0], h[2]), np.cross(h[1], h[3]))
    if abs(c[2]) < 1e-12:
        m = corners.mean(axis=0)
        return float(m[0]), float(m[1])
    return float(c[0] / c[2]), float(c[1] / c[2])


def objects_from_markers(
    markers: Markers, camera: Intrinsics, table_from_camera: Transform, *, radius_m: float
) -> List[orr.Object]:
    """An ``orr.Object`` per marker with id >= 10 (marker id = object id), where the line of sight through
    the marker's centre (where its diagonals cross in the image) meets the table; markers whose line of sight misses the table are left out.
    """
    _check_size("object radius", radius_m)
    objects = []
    for marker_id in sorted(i for i in markers if i >= FIRST_OBJECT_ID):
        u, v = _centre_px(markers[marker_id])
        sight = Ray.new((0.0, 0.0, 0.0), camera.ray_direction(float(u), float(v))).transformed(table_from_camera)
        hit = sight.hit_table()
        if hit is not None:
            objects.append(orr.Object(marker_id, hit[0], hit[1], radius_m, label=f"marker {marker_id}"))
    return objects


def _toml_load(path: Path) -> Dict[str, Any]:
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - the perception extra installs tomli there
        import tomli as tomllib
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except OSError as e:
        raise PerceptionError(f"cannot read {path}: {e.strerror}") from None
    except tomllib.TOMLDecodeError as e:
        raise PerceptionError(f"{path} is not valid TOML: {e}") from None


def load_objects(path: Union[str, Path]) -> List[orr.Object]:
    """Objects from a TOML file of ``[[objects]]`` tables with ``id``, ``x_m``, ``y_m``, ``radius_m`` and an
    optional ``label`` (table frame, metres)."""
    p = Path(path)
    data = _toml_load(p)
    entries = data.get("objects")
    if not isinstance(entries, list) or not entries:
        raise PerceptionError(f"{p}: expected one or more [[objects]] tables with id, x_m, y_m, radius_m")
    objects = []
    for n, e in enumerate(entries):
        try:
            unknown = set(e) - {"id", "x_m", "y_m", "radius_m", "label"}
            if unknown:
                raise ValueError(f"unknown keys {sorted(unknown)}")
            x, y, r = float(e["x_m"]), float(e["y_m"]), float(e["radius_m"])
            if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(r) and r > 0):
                raise ValueError(f"x_m and y_m must be finite and radius_m finite and > 0, got {x}, {y}, {r}")
            objects.append(orr.Object(int(e["id"]), x, y, r, label=str(e.get("label", ""))))
        except (KeyError, TypeError, ValueError) as err:
            what = f"missing key {err}" if isinstance(err, KeyError) else str(err)
            raise PerceptionError(f"{p}: objects[{n}]: {what} (keys: id, x_m, y_m, radius_m, label)") from None
    return objects


def load_table_from_camera(path: Union[str, Path]) -> Transform:
    """``table_from_camera`` from a TOML file holding a ``[recognizer.table_from_camera]`` table (the
    ``calibrate`` output, or a whole daemon config)."""
    p = Path(path)
    table = _toml_load(p).get("recognizer", {}).get("table_from_camera")
    if not isinstance(table, dict):
        raise PerceptionError(
            f"{p} has no [recognizer.table_from_camera] table (make one with `python -m orr.perception calibrate`)"
        )
    try:
        t = [float(v) for v in table["translation_m"]]
        rpy = [float(v) for v in table["rotation_rpy_rad"]]
        if len(t) != 3 or len(rpy) != 3:
            raise ValueError("translation_m and rotation_rpy_rad must have 3 numbers each")
        return Transform.from_rpy(rpy[0], rpy[1], rpy[2], t)
    except (KeyError, TypeError, ValueError) as err:
        raise PerceptionError(f"{p}: bad [recognizer.table_from_camera]: {err}") from None
