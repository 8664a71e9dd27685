"""Landmarks to rays in the camera frame: MediaPipe Pose to COCO-17 and a pointing ray, face landmarks to a
head pose (PnP) and a gaze ray. Frames and head-pose angles are ``orr.adapters``' (OpenCV's camera frame;
HopeNet's yaw and pitch), and the rays are made by its ``pointing_ray`` and ``gaze_ray_from_head_pose``.
"""

from __future__ import annotations

import math
from typing import Optional, Tuple

import numpy as np
import numpy.typing as npt

from orr import adapters
from orr.adapters import Ray
from orr.perception._deps import PerceptionError, cv2
from orr.perception.camera import Intrinsics

__all__ = [
    "FACE_LANDMARKS",
    "FACE_MODEL_M",
    "MEDIAPIPE_TO_COCO",
    "POINTING_METHODS",
    "coco_from_mediapipe",
    "head_pose",
    "head_pose_angles",
    "place_world_landmarks",
    "pointing_ray",
]

# MediaPipe Pose's 33 landmarks at the COCO-17 keypoints, in COCO order (nose, eyes, ears, shoulders,
# elbows, wrists, hips, knees, ankles; "left" is the person's left in both).
MEDIAPIPE_TO_COCO: Tuple[int, ...] = (0, 2, 5, 7, 8, 11, 12, 13, 14, 15, 16, 23, 24, 25, 26, 27, 28)

# A generic head (the widely used six-point model, scaled to an adult's 94 mm outer-eye distance), in a frame
# like the camera's for a face looking straight into it: x toward the image's right, y down, z away from the
# camera, origin at the nose tip, metres. The face looks along -z.
_MODEL_UNIT_M = 0.94e-1 / 450.0
FACE_MODEL_M: npt.NDArray[np.float64] = _MODEL_UNIT_M * np.array(
    [
        [0.0, 0.0, 0.0],  # nose tip
        [0.0, 330.0, 65.0],  # chin
        [-225.0, -170.0, 135.0],  # outer corner of the eye on the image's left (the person's right eye)
        [225.0, -170.0, 135.0],  # outer corner of the eye on the image's right (the person's left eye)
        [-150.0, 150.0, 125.0],  # mouth corner on the image's left
        [150.0, 150.0, 125.0],  # mouth corner on the image's right
    ]
)
# The FaceMesh landmarks at those six points, in the same order.
FACE_LANDMARKS: Tuple[int, ...] = (1, 152, 33, 263, 61, 291)
# Where the gaze starts, in the model frame: between the eyes.
_EYES_M = FACE_MODEL_M[2:4].mean(axis=0)

POINTING_METHODS = ("elbow-wrist", "shoulder-wrist")


def coco_from_mediapipe(landmarks: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """MediaPipe Pose's ``(33, k)`` landmark array to the ``(17, k)`` COCO-17 keypoints ``orr.adapters`` takes."""
    lm = np.asarray(landmarks, dtype=np.float64)
    if lm.ndim != 2 or lm.shape[0] != 33:
        raise ValueError(f"MediaPipe Pose landmarks must have shape (33, k), got {lm.shape}")
    return lm[list(MEDIAPIPE_TO_COCO)]


def pointing_ray(keypoints: npt.ArrayLike, *, method: str = "elbow-wrist", arm: str = "auto") -> Ray:
    """The pointing ray from 3-D COCO-17 keypoints (metres, NaN for missing), starting at the wrist.

    ``method="elbow-wrist"`` is the paper's and ``orr.adapters.pointing_ray``; ``"shoulder-wrist"`` runs from
    the shoulder through the wrist, a baseline about twice as long (see docs/PERCEPTION.md). ``arm`` as in
    the adapters: ``"auto"`` takes the more extended arm.
    """
    if method not in POINTING_METHODS:
        raise ValueError(f"pointing method must be one of {POINTING_METHODS}, got {method!r}")
    k = np.asarray(keypoints, dtype=np.float64)
    if method == "elbow-wrist":
        return adapters.pointing_ray(k, arm=arm)
    if k.shape != (17, 3):
        raise ValueError(f"keypoints must have shape (17, 3) in COCO-17 order, got {k.shape}")
    if arm == "auto":
        arm = max(("right", "left"), key=lambda a: adapters._arm_extension(k, a))
    shoulder, elbow, _ = adapters._ARMS.get(arm, (5, 7, 9))
    # The adapters' elbow-to-wrist ray with the shoulder standing in for the elbow.
    k = k.copy()
    k[elbow] = k[shoulder]
    return adapters.pointing_ray(k, arm=arm)


def _solve_pnp(
    model: npt.NDArray[np.float64], image: npt.NDArray[np.float64], camera: Intrinsics
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """``camera_from_model`` (rotation 3x3, translation 3) from >= 6 point pairs: SQPnP, then Levenberg-Marquardt."""
    cv = cv2()
    obj = np.ascontiguousarray(model, dtype=np.float64).reshape(-1, 1, 3)
    img = np.ascontiguousarray(image, dtype=np.float64).reshape(-1, 1, 2)
    k, dist = camera.matrix, camera.dist_coeffs
    ok, rvec, tvec = cv.solvePnP(obj, img, k, dist, flags=cv.SOLVEPNP_SQPNP)
    if not ok:
        raise PerceptionError("solvePnP found no pose for the landmarks")
    rvec, tvec = cv.solvePnPRefineLM(obj, img, k, dist, rvec, tvec)
    rotation, _ = cv.Rodrigues(rvec)
    return np.asarray(rotation, dtype=np.float64), np.asarray(tvec, dtype=np.float64).ravel()


def head_pose(face_px: npt.ArrayLike, camera: Intrinsics) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The head's rotation (camera from head model) and the point between the eyes (camera frame, metres)
    from the six ``FACE_LANDMARKS`` in pixels, ``(6, 2)``, by PnP against ``FACE_MODEL_M``."""
    px = np.asarray(face_px, dtype=np.float64)
    if px.shape != (6, 2) or not np.all(np.isfinite(px)):
        raise ValueError(f"face landmarks must be 6 finite pixel positions (6, 2), got shape {px.shape}")
    rotation, translation = _solve_pnp(FACE_MODEL_M, px, camera)
    return rotation, rotation @ _EYES_M + translation


def head_pose_angles(rotation: npt.ArrayLike) -> Tuple[float, float]:
    """Yaw and pitch (radians) in HopeNet's convention, as ``orr.adapters.gaze_ray_from_head_pose`` takes
    them, of the facing direction ``R (0, 0, -1)`` of a head model rotated by ``rotation``."""
    d = np.asarray(rotation, dtype=np.float64) @ np.array([0.0, 0.0, -1.0])
    # adapters: direction = (-sin yaw, -cos yaw sin pitch, -cos yaw cos pitch)
    yaw = math.asin(max(-1.0, min(1.0, -float(d[0]))))
    pitch = math.atan2(-float(d[1]), -float(d[2]))
    return yaw, pitch


def gaze_ray(face_px: npt.ArrayLike, camera: Intrinsics, *, eyes_m: Optional[npt.ArrayLike] = None) -> Ray:
    """The head-pose gaze ray in the camera frame from the six face landmarks (pixels); it starts between the
    eyes, placed by the PnP (monocular) or at ``eyes_m`` (e.g. from a depth image)."""
    rotation, eyes = head_pose(face_px, camera)
    yaw, pitch = head_pose_angles(rotation)
    origin = eyes if eyes_m is None else np.asarray(eyes_m, dtype=np.float64)
    return adapters.gaze_ray_from_head_pose(tuple(float(v) for v in origin), yaw, pitch, degrees=False)


def place_world_landmarks(
    world_m: npt.ArrayLike, image_px: npt.ArrayLike, usable: npt.ArrayLike, camera: Intrinsics
) -> npt.NDArray[np.float64]:
    """MediaPipe's metric, hip-centred world landmarks ``(n, 3)`` moved into the camera frame by PnP against
    their image positions ``(n, 2)`` (the monocular depth). Only the ``usable`` ones (a boolean mask, e.g.
    visibility >= 0.5) enter the PnP; at least 6 are needed."""
    world = np.asarray(world_m, dtype=np.float64)
    image = np.asarray(image_px, dtype=np.float64)
    mask = np.asarray(usable, dtype=bool)
    if world.ndim != 2 or world.shape[1] != 3 or image.shape != (world.shape[0], 2) or mask.shape != (world.shape[0],):
        raise ValueError(
            f"world (n, 3), image (n, 2) and usable (n,) must agree, got {world.shape}, {image.shape}, {mask.shape}"
        )
    mask &= np.all(np.isfinite(world), axis=1) & np.all(np.isfinite(image), axis=1)
    if int(mask.sum()) < 6:
        raise PerceptionError(f"too few visible body landmarks to place the pose ({int(mask.sum())}, need 6)")
    rotation, translation = _solve_pnp(world[mask], image[mask], camera)
    return np.asarray(world @ rotation.T + translation, dtype=np.float64)
