"""adapters.py: perception outputs to rays, each against hand-computed cases."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import orr
from orr.adapters import (
    COCO_KEYPOINTS,
    Ray,
    Transform,
    backproject,
    gaze_ray_from_head_pose,
    pointing_ray,
    pointing_ray_from_depth,
)

L_SHOULDER, R_SHOULDER, L_ELBOW, R_ELBOW, L_WRIST, R_WRIST = 5, 6, 7, 8, 9, 10


def approx3(v: tuple[float, float, float]) -> object:
    return pytest.approx(v, abs=1e-9)


def person() -> np.ndarray:
    """Right arm straight out along +x; left arm bent 90 degrees at the elbow (forearm along +y)."""
    k = np.full((17, 3), np.nan)
    k[R_SHOULDER], k[R_ELBOW], k[R_WRIST] = (0.0, 0.0, 0.0), (0.3, 0.0, 0.0), (0.6, 0.0, 0.0)
    k[L_SHOULDER], k[L_ELBOW], k[L_WRIST] = (0.0, 0.2, 0.0), (0.3, 0.2, 0.0), (0.3, 0.5, 0.0)
    return k


def test_coco_order() -> None:
    assert len(COCO_KEYPOINTS) == 17
    assert COCO_KEYPOINTS[L_SHOULDER] == "left_shoulder" and COCO_KEYPOINTS[R_WRIST] == "right_wrist"


def test_pointing_ray_starts_at_the_wrist_along_the_forearm() -> None:
    ray = pointing_ray(person(), arm="left")
    assert ray.origin == approx3((0.3, 0.5, 0.0))
    assert ray.direction == approx3((0.0, 1.0, 0.0))


def test_auto_picks_the_more_extended_arm() -> None:
    ray = pointing_ray(person())
    assert ray.origin == approx3((0.6, 0.0, 0.0))
    assert ray.direction == approx3((1.0, 0.0, 0.0))


def test_auto_skips_an_arm_with_a_missing_keypoint() -> None:
    k = person()
    k[R_WRIST] = np.nan
    assert pointing_ray(k).origin == approx3((0.3, 0.5, 0.0))


def test_direction_is_normalised() -> None:
    k = person()
    k[R_WRIST] = (0.6, 0.3, -0.3)  # forearm (0.3, 0.3, -0.3)
    d = pointing_ray(k, arm="right").direction
    s = 1.0 / math.sqrt(3.0)
    assert d == approx3((s, s, -s))


def test_pointing_ray_errors() -> None:
    k = person()
    k[L_WRIST] = k[L_ELBOW]
    with pytest.raises(orr.CueError, match="ray direction must be non-zero"):
        pointing_ray(k, arm="left")
    with pytest.raises(orr.NonFiniteError, match="elbow keypoint must be finite"):
        pointing_ray(np.full((17, 3), np.nan), arm="auto")
    with pytest.raises(orr.InvalidParameterError, match=r"shape \(17, 3\)"):
        pointing_ray(np.zeros((18, 3)))
    with pytest.raises(orr.InvalidParameterError, match="arm must be"):
        pointing_ray(person(), arm="both")


def test_backproject_pinhole() -> None:
    p = backproject(420.0, 240.0, 2.0, fx=600.0, fy=600.0, cx=320.0, cy=240.0)
    np.testing.assert_allclose(p, [1.0 / 3.0, 0.0, 2.0])
    p = backproject(320.0, 90.0, 1.5, fx=500.0, fy=300.0, cx=320.0, cy=240.0)
    np.testing.assert_allclose(p, [0.0, -0.75, 1.5])


def pixels() -> np.ndarray:
    """Right arm: shoulder (260, 240), elbow (320, 240), wrist (380, 240); left arm bent."""
    k = np.full((17, 2), np.nan)
    k[R_SHOULDER], k[R_ELBOW], k[R_WRIST] = (260, 240), (320, 240), (380, 240)
    k[L_SHOULDER], k[L_ELBOW], k[L_WRIST] = (260, 200), (300, 200), (300, 150)
    return k


INTRINSICS: dict[str, Any] = {"fx": 600.0, "fy": 600.0, "cx": 320.0, "cy": 240.0}


def test_pointing_ray_from_depth_lifts_the_keypoints() -> None:
    depth = np.full((480, 640), 2.0)
    ray = pointing_ray_from_depth(pixels(), depth, **INTRINSICS)
    # elbow (320, 240) at 2 m -> (0, 0, 2); wrist (380, 240) -> (60 * 2 / 600, 0, 2) = (0.2, 0, 2).
    assert ray.origin == approx3((0.2, 0.0, 2.0))
    assert ray.direction == approx3((1.0, 0.0, 0.0))


def test_depth_holes_and_millimetres() -> None:
    depth = np.full((480, 640), 2000, dtype=np.uint16)
    depth[239:242, 379:382] = 0  # a hole around the wrist: the window's median fills it
    ray = pointing_ray_from_depth(pixels(), depth, **INTRINSICS, depth_scale=0.001, arm="right")
    assert ray.origin == approx3((0.2, 0.0, 2.0))


def test_no_depth_around_a_keypoint_is_a_cue_error() -> None:
    depth = np.zeros((480, 640))
    with pytest.raises(orr.CueError, match=r"no valid depth within 2 px of pixel \(320.0, 240.0\)"):
        pointing_ray_from_depth(pixels(), depth, **INTRINSICS, arm="right")


def test_scores_in_a_third_column_are_ignored() -> None:
    k = np.concatenate([pixels(), np.ones((17, 1))], axis=1)
    depth = np.full((480, 640), 2.0)
    assert pointing_ray_from_depth(k, depth, **INTRINSICS) == pointing_ray_from_depth(pixels(), depth, **INTRINSICS)


@pytest.mark.parametrize(
    ("yaw", "pitch", "expected"),
    [
        (0.0, 0.0, (0.0, 0.0, -1.0)),  # into the camera
        (90.0, 0.0, (-1.0, 0.0, 0.0)),  # toward the image's left
        (-90.0, 0.0, (1.0, 0.0, 0.0)),
        (0.0, 30.0, (0.0, -0.5, -math.sqrt(3) / 2)),  # up
        (0.0, -90.0, (0.0, 1.0, 0.0)),  # straight down in the image
    ],
)
def test_gaze_from_head_pose_follows_hopenet(yaw: float, pitch: float, expected: tuple[float, float, float]) -> None:
    ray = gaze_ray_from_head_pose((0.1, 0.2, 1.5), yaw, pitch, roll=25.0)
    assert ray.origin == approx3((0.1, 0.2, 1.5))
    assert ray.direction == approx3(expected)


def test_gaze_in_radians_and_roll_does_not_move_it() -> None:
    a = gaze_ray_from_head_pose((0.0, 0.0, 1.0), math.pi / 6, 0.2, 0.0, degrees=False)
    b = gaze_ray_from_head_pose((0.0, 0.0, 1.0), 30.0, math.degrees(0.2), 80.0)
    np.testing.assert_allclose(a.direction, b.direction, atol=1e-12)
    with pytest.raises(orr.NonFiniteError):
        gaze_ray_from_head_pose((0.0, 0.0, 1.0), float("nan"), 0.0)


def test_transform_from_rpy_matches_hand_computation() -> None:
    t = Transform.from_rpy(0.0, 0.0, 90.0, (1.0, 2.0, 3.0), degrees=True)
    np.testing.assert_allclose(t.apply_point((1.0, 0.0, 0.0)), [1.0, 3.0, 3.0], atol=1e-12)
    np.testing.assert_allclose(t.apply_direction((1.0, 0.0, 0.0)), [0.0, 1.0, 0.0], atol=1e-12)
    # roll = pi: the camera looking down, y and z flipped.
    down = Transform.from_rpy(math.pi, 0.0, 0.0, (1.0, 0.5, 1.0))
    np.testing.assert_allclose(down.rotation, np.diag([1.0, -1.0, -1.0]), atol=1e-12)


def test_transform_matrix_inverse_and_composition() -> None:
    m = np.array([[0.0, -1.0, 0.0, 1.0], [1.0, 0.0, 0.0, 2.0], [0.0, 0.0, 1.0, 3.0], [0.0, 0.0, 0.0, 1.0]])
    t = Transform(m)
    np.testing.assert_array_equal(t.matrix, m)
    assert Transform.from_rotation_translation(m[:3, :3], m[:3, 3]).matrix.tolist() == m.tolist()
    np.testing.assert_allclose((t.inverse() @ t).matrix, np.eye(4), atol=1e-12)
    np.testing.assert_allclose(t.inverse().apply_point(t.apply_point((0.3, 0.4, 0.5))), [0.3, 0.4, 0.5])


def test_transform_rejects_non_rigid_matrices() -> None:
    with pytest.raises(orr.InvalidParameterError, match="orthonormal"):
        Transform(np.diag([2.0, 1.0, 1.0, 1.0]))
    with pytest.raises(orr.InvalidParameterError, match="orthonormal"):
        Transform(np.diag([-1.0, 1.0, 1.0, 1.0]))  # a reflection
    with pytest.raises(orr.InvalidParameterError, match="4x4"):
        Transform(np.eye(3))


def test_a_camera_ray_reaches_the_table_and_the_recognizer() -> None:
    table_from_camera = Transform.from_rpy(math.pi, 0.0, 0.0, (1.0, 0.5, 1.0))
    camera_ray = Ray.new((0.5, 0.0, 0.2), (0.0, 0.0, 3.0))
    table_ray = table_from_camera.apply_ray(camera_ray)
    assert table_ray.origin == approx3((1.5, 0.5, 0.8))
    assert table_ray.direction == approx3((0.0, 0.0, -1.0))
    hit = table_ray.hit_table()
    assert hit is not None and hit == pytest.approx((1.5, 0.5))
    assert Ray.new((0, 0, 1), (0, 0, 1)).hit_table() is None
    rec = orr.Recognizer(orr.RecognizerConfig.paper())
    rec.set_objects([orr.Object(2, 1.5, 0.5, 0.04)])
    for _ in range(6):
        rec.observe_pointing_ray(*table_ray)
        ref = rec.step()
    assert ref.object_id == 2
