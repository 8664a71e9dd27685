"""Test fixtures: images of a table with ArUco markers, rendered through a known camera.

Each marker is drawn with ``cv2.aruco.generateImageMarker`` (with a white quiet zone), its corners are
projected through the camera, and ``warpPerspective`` pastes it onto a grey canvas.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Optional, Sequence, Tuple

import cv2
import numpy as np
import numpy.typing as npt

from orr.adapters import Transform
from orr.perception.calibrate import marker_corners_m
from orr.perception.camera import Intrinsics

WIDTH_M, DEPTH_M, MARKER_M = 2.0, 1.0, 0.10
CAMERA = Intrinsics(900.0, 900.0, 640.0, 360.0)
IMAGE_SIZE = (1280, 720)
_MARKER_PX = 240  # the black square; the quiet zone adds a quarter of it on each side
_QUIET_PX = 60


def look_at(eye: Sequence[float], target: Sequence[float]) -> Transform:
    """``table_from_camera`` of a camera at ``eye`` (table frame) looking at ``target``, image x along the table's x."""
    z = np.subtract(target, eye).astype(np.float64)
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return Transform.from_rotation_translation(np.column_stack([x, y, z]), eye)


def _square(centre: Tuple[float, float], side_m: float) -> npt.NDArray[np.float64]:
    cx, cy, h = centre[0], centre[1], side_m / 2.0
    return np.array([[cx - h, cy + h, 0.0], [cx + h, cy + h, 0.0], [cx + h, cy - h, 0.0], [cx - h, cy - h, 0.0]])


def render(
    table_from_camera: Transform,
    *,
    markers: Optional[Dict[int, Tuple[float, float]]] = None,
    omit: Sequence[int] = (),
    camera: Intrinsics = CAMERA,
    size: Tuple[int, int] = IMAGE_SIZE,
) -> npt.NDArray[np.uint8]:
    """A BGR image of the table seen by ``camera`` at ``table_from_camera``: markers 0-3 at the table's corners
    (the issue's layout) but those in ``omit``, plus ``markers`` (id to centre, table frame, same side) on a grey canvas.
    """
    cam = table_from_camera.inverse()
    rvec = cv2.Rodrigues(cam.rotation)[0]
    tvec = cam.translation
    dictionary = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_4X4_50)
    canvas = np.full((size[1], size[0]), 128, np.uint8)
    squares = {i: marker_corners_m(i, MARKER_M, WIDTH_M, DEPTH_M) for i in range(4) if i not in omit}
    squares.update({i: _square(c, MARKER_M) for i, c in (markers or {}).items()})
    grow = (_MARKER_PX + 2 * _QUIET_PX) / _MARKER_PX
    for marker_id, corners in squares.items():
        tile = cv2.copyMakeBorder(
            cv2.aruco.generateImageMarker(dictionary, marker_id, _MARKER_PX),
            _QUIET_PX,
            _QUIET_PX,
            _QUIET_PX,
            _QUIET_PX,
            cv2.BORDER_CONSTANT,
            value=255,
        )
        centre = corners.mean(axis=0)
        outer = centre + (corners - centre) * grow
        px, _ = cv2.projectPoints(outer, rvec, tvec, camera.matrix, camera.dist_coeffs)
        n = tile.shape[0] - 1
        src = np.array([[0, 0], [n, 0], [n, n], [0, n]], np.float32)
        h = cv2.getPerspectiveTransform(src, px.reshape(4, 2).astype(np.float32))
        warped = cv2.warpPerspective(tile, h, size, flags=cv2.INTER_LINEAR)
        mask = cv2.warpPerspective(np.full_like(tile, 255), h, size, flags=cv2.INTER_LINEAR)
        alpha = mask.astype(np.float32) / 255.0
        canvas = (canvas * (1 - alpha) + warped * alpha).astype(np.uint8)
    return np.asarray(cv2.cvtColor(canvas, cv2.COLOR_GRAY2BGR), dtype=np.uint8)


def project(
    table_from_camera: Transform, points_m: npt.ArrayLike, camera: Intrinsics = CAMERA
) -> npt.NDArray[np.float64]:
    """Pixels ``(n, 2)`` of table-frame points ``(n, 3)``."""
    cam = table_from_camera.inverse()
    px, _ = cv2.projectPoints(
        np.asarray(points_m, np.float64).reshape(-1, 3),
        cv2.Rodrigues(cam.rotation)[0],
        cam.translation,
        camera.matrix,
        camera.dist_coeffs,
    )
    return np.asarray(px, np.float64).reshape(-1, 2)


def rotation_error_deg(a: Transform, b: Transform) -> float:
    """The angle of the rotation between two transforms, degrees."""
    r = a.rotation.T @ b.rotation
    return float(np.degrees(np.arccos(np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0))))


def translation_error_m(a: Transform, b: Transform) -> float:
    """The distance between two transforms' translations, metres."""
    return float(np.linalg.norm(a.translation - b.translation))
