"""Pinhole camera intrinsics and lens distortion, as OpenCV takes them."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Tuple

import numpy as np
import numpy.typing as npt

__all__ = ["Intrinsics", "parse_floats"]


def parse_floats(name: str, text: str, count: Tuple[int, ...]) -> Tuple[float, ...]:
    """``"a,b,c"`` to floats; ``ValueError`` naming ``name`` unless there are ``count`` finite numbers."""
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        raise ValueError(
            f"{name} must be {' or '.join(map(str, count))} comma-separated numbers, got {text!r}"
        ) from None
    if len(values) not in count:
        raise ValueError(
            f"{name} must have {' or '.join(map(str, count))} comma-separated numbers, got {len(values)} in {text!r}"
        )
    if not all(math.isfinite(v) for v in values):
        raise ValueError(f"{name} must be finite, got {text!r}")
    return values


@dataclass(frozen=True)
class Intrinsics:
    """Focal lengths and principal point in pixels, and OpenCV's distortion ``(k1, k2, p1, p2, k3)``."""

    fx: float
    fy: float
    cx: float
    cy: float
    dist: Tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        for name in ("fx", "fy"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"camera {name} must be finite and > 0 pixels, got {value}")
        for name in ("cx", "cy"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"camera {name} must be finite, got {getattr(self, name)}")
        if len(self.dist) not in (4, 5, 8) or not all(math.isfinite(v) for v in self.dist):
            raise ValueError(f"distortion must be 4, 5 or 8 finite coefficients (k1,k2,p1,p2[,k3...]), got {self.dist}")

    @staticmethod
    def parse(camera: str, dist: str = "") -> "Intrinsics":
        """From ``"fx,fy,cx,cy"`` and an optional ``"k1,k2,p1,p2[,k3]"``."""
        fx, fy, cx, cy = parse_floats("--camera", camera, (4,))
        d = parse_floats("--dist", dist, (4, 5, 8)) if dist else (0.0,) * 5
        return Intrinsics(fx, fy, cx, cy, d)

    @staticmethod
    def guess(width_px: int, height_px: int) -> "Intrinsics":
        """A stand-in for an uncalibrated webcam: focal length = image width (about 53 deg across), centred."""
        return Intrinsics(float(width_px), float(width_px), width_px / 2.0, height_px / 2.0)

    @property
    def matrix(self) -> npt.NDArray[np.float64]:
        """The 3x3 camera matrix ``K``."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def dist_coeffs(self) -> npt.NDArray[np.float64]:
        """The distortion coefficients as an array."""
        return np.asarray(self.dist, dtype=np.float64)

    def ray_direction(self, u: float, v: float) -> npt.NDArray[np.float64]:
        """The camera-frame direction (z = 1) of the line of sight through pixel ``(u, v)``, undistorted."""
        if not any(self.dist):
            return np.array([(u - self.cx) / self.fx, (v - self.cy) / self.fy, 1.0])
        from orr.perception._deps import cv2

        p = cv2().undistortPoints(np.array([[[u, v]]], dtype=np.float64), self.matrix, self.dist_coeffs)
        return np.array([float(p[0, 0, 0]), float(p[0, 0, 1]), 1.0])
