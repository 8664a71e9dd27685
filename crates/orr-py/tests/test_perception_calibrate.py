"""orr.perception.calibrate: table calibration from ArUco markers on images rendered through known cameras,
objects from markers, and the `calibrate` command (its TOML checked by the real orr-daemon)."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from typing import Callable, Dict, Tuple

import numpy as np
import numpy.typing as npt
import pytest

cv2 = pytest.importorskip("cv2", reason="the perception extra is not installed (scripts/perception-setup.sh)")

if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib

import _scenes as scenes  # noqa: E402
from _daemon import require_daemon  # noqa: E402

import orr  # noqa: E402
from orr.adapters import Ray, Transform  # noqa: E402
from orr.perception.calibrate import (  # noqa: E402
    MarkersMissingError,
    calibrate_table,
    load_objects,
    marker_corners_m,
    objects_from_markers,
    rpy_from_rotation,
)

# Camera poses (eye in the table frame) around the 2 m x 1 m table, all looking at its middle.
EYES = {"front": (1.0, -0.9, 1.3), "front-left": (0.6, -1.0, 1.4), "high-right": (1.3, -0.7, 1.6)}
TARGET = (1.0, 0.45, 0.0)

Image = npt.NDArray[np.uint8]


def _blur(img: Image) -> Image:
    return np.asarray(cv2.GaussianBlur(img, (0, 0), 1.5), np.uint8)


def _noise(img: Image) -> Image:
    rng = np.random.default_rng(7)
    return np.clip(img + rng.normal(0.0, 6.0, img.shape), 0, 255).astype(np.uint8)


def _hide_part_of_marker_2(table_from_camera: Transform) -> Callable[[Image], Image]:
    """A light-grey patch over a quarter of marker 2's code and the right half of its white quiet zone: the
    marker is partly hidden, its black border still whole."""

    def hide(img: Image) -> Image:
        c = marker_corners_m(2, scenes.MARKER_M, scenes.WIDTH_M, scenes.DEPTH_M)
        cx, cy = c[:, :2].mean(axis=0)
        h, cell = scenes.MARKER_M / 2, scenes.MARKER_M / 6
        out = img.copy()
        for quad in (
            [[cx, cy, 0], [cx + 2 * cell, cy, 0], [cx + 2 * cell, cy + 2 * cell, 0], [cx, cy + 2 * cell, 0]],
            [
                [cx + h + 0.2 * cell, cy - 2 * h, 0],
                [cx + 2 * h, cy - 2 * h, 0],
                [cx + 2 * h, cy + 2 * h, 0],
                [cx + h + 0.2 * cell, cy + 2 * h, 0],
            ],
        ):
            cv2.fillPoly(out, [scenes.project(table_from_camera, quad).astype(np.int32)], (200, 200, 200))
        return out

    return hide


CONDITIONS: Dict[str, Callable[[Transform], Callable[[Image], Image]]] = {
    "clean": lambda t: lambda img: img,
    "blur": lambda t: _blur,
    "noise": lambda t: _noise,
    "blur-and-noise": lambda t: lambda img: _noise(_blur(img)),
    "marker-partly-hidden": lambda t: lambda img: _noise(_blur(_hide_part_of_marker_2(t)(img))),
}


@pytest.mark.parametrize("condition", sorted(CONDITIONS))
@pytest.mark.parametrize("eye", sorted(EYES))
def test_the_camera_pose_comes_back_within_1_cm_and_half_a_degree(eye: str, condition: str) -> None:
    truth = scenes.look_at(EYES[eye], TARGET)
    image = CONDITIONS[condition](truth)(scenes.render(truth))
    cal = calibrate_table(
        image, scenes.CAMERA, marker_size_m=scenes.MARKER_M, width_m=scenes.WIDTH_M, depth_m=scenes.DEPTH_M
    )
    assert scenes.translation_error_m(cal.table_from_camera, truth) < 0.01
    assert scenes.rotation_error_deg(cal.table_from_camera, truth) < 0.5
    assert 0.0 < cal.reprojection_error_px < 1.0


def test_a_wrong_marker_size_moves_the_camera_in_proportion() -> None:
    # The scale of the scene comes from the marker size: halving it halves the camera's distance to the table.
    truth = scenes.look_at(EYES["front"], TARGET)
    image = scenes.render(truth)
    right = calibrate_table(
        image, scenes.CAMERA, marker_size_m=scenes.MARKER_M, width_m=scenes.WIDTH_M, depth_m=scenes.DEPTH_M
    )
    half = calibrate_table(
        image, scenes.CAMERA, marker_size_m=scenes.MARKER_M / 2, width_m=scenes.WIDTH_M / 2, depth_m=scenes.DEPTH_M / 2
    )
    assert half.table_from_camera.translation == pytest.approx(right.table_from_camera.translation / 2, abs=1e-3)


def test_a_missing_marker_raises_naming_its_id() -> None:
    truth = scenes.look_at(EYES["front"], TARGET)
    with pytest.raises(MarkersMissingError, match=r"ids 1, 3 not found \(found: 0, 2\)") as err:
        calibrate_table(scenes.render(truth, omit=(1, 3)), scenes.CAMERA, marker_size_m=0.1, width_m=2.0, depth_m=1.0)
    assert err.value.missing == (1, 3)


@pytest.mark.parametrize(
    ("sizes", "message"),
    [((0.0, 2.0, 1.0), "marker size"), ((0.1, -2.0, 1.0), "table width"), ((0.6, 2.0, 1.0), "must fit")],
)
def test_bad_sizes_are_value_errors(sizes: Tuple[float, float, float], message: str) -> None:
    image = np.zeros((10, 10, 3), np.uint8)
    with pytest.raises(ValueError, match=message):
        calibrate_table(image, scenes.CAMERA, marker_size_m=sizes[0], width_m=sizes[1], depth_m=sizes[2])


@pytest.mark.parametrize("rpy", [(0.0, 0.0, 0.0), (-2.2, 0.1, 0.3), (0.4, -1.2, -3.0), (3.0, 0.7, 1.5)])
def test_rpy_round_trips_through_the_configs_convention(rpy: Tuple[float, float, float]) -> None:
    r = Transform.from_rpy(*rpy, (0.0, 0.0, 0.0)).rotation
    back = Transform.from_rpy(*rpy_from_rotation(r), (0.0, 0.0, 0.0)).rotation
    assert back == pytest.approx(r, abs=1e-12)


def test_the_toml_table_maps_camera_rays_as_the_recogniser_does() -> None:
    # The core reads the printed table and maps a camera-frame ray itself: it must land where ours does.
    truth = scenes.look_at(EYES["front-left"], TARGET)
    cal = calibrate_table(scenes.render(truth), scenes.CAMERA, marker_size_m=0.1, width_m=2.0, depth_m=1.0)
    config = orr.RecognizerConfig.from_toml_str(cal.to_toml())
    sight = Ray.new((0.0, 0.0, 0.0), scenes.CAMERA.ray_direction(700.0, 420.0))
    ours = sight.transformed(cal.table_from_camera).hit_table()
    assert ours is not None
    rec = orr.Recognizer(config)
    rec.set_objects([orr.Object(1, ours[0], ours[1], 0.04), orr.Object(2, 2.0 - ours[0], 1.0 - ours[1], 0.04)])
    for _ in range(15):
        rec.observe_pointing_ray(sight.origin, sight.direction, frame="camera")
        ref = rec.step()
    assert (ref.state, ref.object_id) == ("recognized", 1)
    assert ref.peak == pytest.approx(ours, abs=0.06)


def test_objects_come_from_markers_with_ids_of_10_and_above() -> None:
    truth = scenes.look_at(EYES["front"], TARGET)
    placed = {10: (0.6, 0.4), 17: (1.4, 0.62)}
    image = scenes.render(truth, markers=placed)
    cal = calibrate_table(image, scenes.CAMERA, marker_size_m=0.1, width_m=2.0, depth_m=1.0)
    objects = objects_from_markers(cal.markers, scenes.CAMERA, cal.table_from_camera, radius_m=0.05)
    assert [o.id for o in objects] == [10, 17]
    for o in objects:
        assert (o.x, o.y) == pytest.approx(placed[o.id], abs=0.005)
        assert o.radius == pytest.approx(0.05)
    with pytest.raises(ValueError, match="object radius"):
        objects_from_markers(cal.markers, scenes.CAMERA, cal.table_from_camera, radius_m=0.0)


def test_objects_load_from_a_toml_list(tmp_path: Path) -> None:
    good = tmp_path / "objects.toml"
    good.write_text(
        '[[objects]]\nid = 1\nx_m = 0.5\ny_m = 0.4\nradius_m = 0.04\nlabel = "cup"\n\n[[objects]]\nid = 2\nx_m = 1.5\ny_m = 0.5\nradius_m = 0.05\n'
    )
    objects = load_objects(good)
    assert [(o.id, o.x, o.y, o.radius, o.label) for o in objects] == [
        (1, 0.5, 0.4, 0.04, "cup"),
        (2, 1.5, 0.5, 0.05, ""),
    ]
    bad = tmp_path / "bad.toml"
    bad.write_text("[[objects]]\nid = 1\nx_m = 0.5\nradius_m = 0.04\n")
    with pytest.raises(orr.perception.PerceptionError, match=r"objects\[0\]: missing key 'y_m'"):
        load_objects(bad)
    bad.write_text("[[objects]]\nid = 1\nx_m = 0.5\ny_m = 0.5\nradius_m = -1.0\n")
    with pytest.raises(orr.perception.PerceptionError, match=r"objects\[0\]"):
        load_objects(bad)


# --------------------------------------------------------------------------------------------
# The command
# --------------------------------------------------------------------------------------------


def _calibrate(*args: str) -> "subprocess.CompletedProcess[str]":
    return subprocess.run(
        [sys.executable, "-m", "orr.perception", "calibrate", *args], capture_output=True, text=True, timeout=120
    )


def _camera_arg() -> str:
    c = scenes.CAMERA
    return f"{c.fx},{c.fy},{c.cx},{c.cy}"


def test_calibrate_prints_a_table_the_daemon_accepts(tmp_path: Path) -> None:
    daemon = require_daemon()
    truth = scenes.look_at(EYES["high-right"], TARGET)
    image = tmp_path / "table.png"
    cv2.imwrite(str(image), scenes.render(truth))
    run = _calibrate("--image", str(image), "--camera", _camera_arg(), "--marker-size-m", "0.1", "--table", "2.0x1.0")
    assert run.returncode == 0, run.stderr
    assert "reprojection error" in run.stderr and "px RMS" in run.stderr
    table = tomllib.loads(run.stdout)["recognizer"]["table_from_camera"]
    roll, pitch, yaw = table["rotation_rpy_rad"]
    got = Transform.from_rpy(roll, pitch, yaw, table["translation_m"])
    assert scenes.translation_error_m(got, truth) < 0.01 and scenes.rotation_error_deg(got, truth) < 0.5
    # Inside a config, next to other tables, the real binary accepts it.
    config = tmp_path / "orr-daemon.toml"
    config.write_text('[daemon]\nservice_prefix = "calibrated"\n\n' + run.stdout)
    check = subprocess.run([str(daemon), "config", "check", str(config)], capture_output=True, text=True, timeout=60)
    assert check.returncode == 0, check.stdout + check.stderr
    shown = subprocess.run(
        [str(daemon), "config", "show", "--config", str(config)], capture_output=True, text=True, timeout=60
    )
    assert shown.returncode == 0, shown.stderr
    shown_table = tomllib.loads(shown.stdout)["recognizer"]["table_from_camera"]
    assert shown_table["translation_m"] == pytest.approx(table["translation_m"])
    # A broken table is refused by the same check, so the check above could fail.
    config.write_text(run.stdout.replace("translation_m = [", "translation_m = [1.0, "))
    assert (
        subprocess.run([str(daemon), "config", "check", str(config)], capture_output=True, timeout=60).returncode == 2
    )


def test_calibrate_out_writes_the_table_to_a_file(tmp_path: Path) -> None:
    image = tmp_path / "table.png"
    cv2.imwrite(str(image), scenes.render(scenes.look_at(EYES["front"], TARGET)))
    out = tmp_path / "table.toml"
    run = _calibrate(
        "--image", str(image), "--camera", _camera_arg(), "--marker-size-m", "0.1", "--table", "2x1", "--out", str(out)
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout == ""
    assert "[recognizer.table_from_camera]" in out.read_text()
    assert orr.perception.calibrate.load_table_from_camera(out).translation == pytest.approx(EYES["front"], abs=0.01)


def test_calibrate_exits_2_naming_the_missing_marker(tmp_path: Path) -> None:
    image = tmp_path / "table.png"
    cv2.imwrite(str(image), scenes.render(scenes.look_at(EYES["front"], TARGET), omit=(2,)))
    run = _calibrate("--image", str(image), "--camera", _camera_arg(), "--marker-size-m", "0.1", "--table", "2.0x1.0")
    assert run.returncode == 2
    assert "ids 2 not found" in run.stderr and "Traceback" not in run.stderr
    assert run.stdout == ""


@pytest.mark.parametrize(
    ("args", "code", "message"),
    [
        (["--camera", "900,900,640"], 2, "--camera must have 4"),
        (["--table", "2.0"], 2, "--table must be WIDTHxDEPTH"),
        (["--marker-size-m", "0"], 2, "marker size must be finite and > 0"),
        (["--image", "/nonexistent/table.png"], 1, "does not exist"),
    ],
)
def test_calibrate_errors_are_one_line_without_a_traceback(
    tmp_path: Path, args: list[str], code: int, message: str
) -> None:
    image = tmp_path / "table.png"
    cv2.imwrite(str(image), scenes.render(scenes.look_at(EYES["front"], TARGET)))
    base = {"--image": str(image), "--camera": _camera_arg(), "--marker-size-m": "0.1", "--table": "2.0x1.0"}
    base.update(dict(zip(args[::2], args[1::2])))
    run = _calibrate(*[x for kv in base.items() for x in kv])
    assert run.returncode == code, run.stderr
    assert message in run.stderr and "Traceback" not in run.stderr
    assert math.isfinite(code)
