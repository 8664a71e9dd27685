"""Perception into the daemon: keypoints and head pose through ``orr.adapters`` to cues, through
``orr.Client`` to a running ``orr-daemon``, printing the referents it sends back.

The pipeline is the paper's: a camera sees the person across the table; a pose estimator
(OpenPifPaf) gives COCO-17 keypoints, a head-pose estimator (HopeNet) yaw, pitch and roll; the
adapters turn the forearm into a pointing ray and the head pose into a gaze ray in the camera frame;
``table_from_camera`` (the camera's pose on the table, from calibration) maps them to the table
frame, and the daemon intersects them with the table.

This example has no camera: ``--synthetic`` (the default, and the only source here) renders a
simulated person who looks and points at the objects in turn, as 3-D keypoints and a head pose in
the camera frame with some noise, exactly what the detectors would hand over. To use real
detectors, replace ``SyntheticPerson.observe`` with their output per frame: ``keypoints`` (17, 3)
in metres in the camera frame (NaN where undetected; for 2-D keypoints plus a depth image use
``orr.adapters.pointing_ray_from_depth``), ``head`` (the head's position, metres, camera frame) and
``yaw``, ``pitch``, ``roll`` in degrees.

Run::

    orr-daemon run --service-prefix orr &
    python examples/perception_publisher.py --service-prefix orr --duration 20
    # referent: tick 15 person 0 recognized object 1 (red cup) confidence 0.99 ...
"""

from __future__ import annotations

import argparse
import math
import signal
import sys
import time
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

import orr
from orr.adapters import Ray, Transform, gaze_ray_from_head_pose, pointing_ray

# The objects on the table: (id, x, y, radius, label), table frame, metres.
OBJECTS = [
    (1, 0.40, 0.55, 0.05, "red cup"),
    (2, 1.00, 0.35, 0.04, "blue box"),
    (3, 1.60, 0.60, 0.05, "green ball"),
]

# COCO-17 indices used below.
NOSE, L_EYE, R_EYE, L_EAR, R_EAR = 0, 1, 2, 3, 4
L_SHOULDER, R_SHOULDER, L_ELBOW, R_ELBOW, L_WRIST, R_WRIST = 5, 6, 7, 8, 9, 10


def camera_on_the_far_side() -> Transform:
    """``table_from_camera`` of a camera at (1.0, 1.6, 0.9) m in the table frame, across the table
    from the person, looking back at them and 31 degrees down. Camera axes are OpenCV's: x right in
    the image, y down, z forward."""
    forward = np.array([0.0, -1.0, -0.6])
    forward /= np.linalg.norm(forward)
    right = np.array([-1.0, 0.0, 0.0])  # looking along -y, the image's right is the table's -x
    down = np.cross(forward, right)  # y = z x x for a right-handed x, y, z
    rotation = np.column_stack([right, down, forward])
    return Transform.from_rotation_translation(rotation, [1.0, 1.6, 0.9])


@dataclass(frozen=True)
class Observation:
    """What the detectors report for one camera frame, in the camera frame."""

    keypoints: npt.NDArray[np.float64]  # (17, 3), metres, NaN where undetected
    head: Tuple[float, float, float]  # metres
    yaw: float  # degrees, HopeNet's convention
    pitch: float
    roll: float


def hopenet_angles(direction_camera: npt.ArrayLike) -> Tuple[float, float]:
    """Yaw and pitch (degrees) whose HopeNet gaze is ``direction_camera``: the inverse of
    ``gaze_ray_from_head_pose``, ``d = (-sin yaw, -cos yaw sin pitch, -cos yaw cos pitch)``."""
    d = np.asarray(direction_camera, dtype=np.float64)
    d = d / np.linalg.norm(d)
    yaw = math.asin(max(-1.0, min(1.0, -d[0])))
    pitch = math.atan2(-d[1], -d[2])
    return math.degrees(yaw), math.degrees(pitch)


class SyntheticPerson:
    """A person standing at the near edge of the table (y < 0) who looks at a target object and
    points at it with the right arm, seen by the camera ``table_from_camera``."""

    def __init__(self, table_from_camera: Transform, *, x: float = 1.0, seed: int = 7) -> None:
        self.table_from_camera = table_from_camera
        self.camera_from_table = table_from_camera.inverse()
        self.rng = np.random.default_rng(seed)
        self.x = x
        self.y = -0.35
        self.eyes = np.array([x, self.y + 0.08, 0.80])  # table frame, metres above the table top

    def observe(self, target: Tuple[float, float]) -> Observation:
        """One frame while the person refers to ``target`` (x, y on the table)."""
        t = np.array([target[0], target[1], 0.0])
        k = np.full((17, 3), np.nan)  # the table hides hips, knees and ankles
        eyes = self.eyes
        k[NOSE] = eyes + (0.0, 0.06, -0.04)
        k[L_EYE], k[R_EYE] = eyes + (-0.03, 0.0, 0.0), eyes + (0.03, 0.0, 0.0)
        k[L_EAR], k[R_EAR] = eyes + (-0.08, -0.06, -0.02), eyes + (0.08, -0.06, -0.02)
        # Facing +y, the person's right is +x.
        r_shoulder = np.array([self.x + 0.18, self.y, 0.55])
        l_shoulder = np.array([self.x - 0.18, self.y, 0.55])
        k[R_SHOULDER], k[L_SHOULDER] = r_shoulder, l_shoulder
        # The right arm points straight at the target: shoulder, elbow and wrist on one line.
        u = (t - r_shoulder) / np.linalg.norm(t - r_shoulder)
        k[R_ELBOW], k[R_WRIST] = r_shoulder + 0.30 * u, r_shoulder + 0.56 * u
        # The left arm rests on the table edge, bent at the elbow.
        k[L_ELBOW] = l_shoulder + (0.02, 0.05, -0.28)
        k[L_WRIST] = k[L_ELBOW] + (0.06, 0.24, 0.0)
        k[:11] += self.rng.normal(0.0, 0.008, size=(11, 3))  # detector noise, about 1 cm
        keypoints = np.array([self.camera_from_table.apply_point(p) if np.all(np.isfinite(p)) else p for p in k])
        gaze = self.camera_from_table.apply_direction(t - eyes)
        yaw, pitch = hopenet_angles(gaze)
        yaw += float(self.rng.normal(0.0, 2.0))  # HopeNet's error is a few degrees
        pitch += float(self.rng.normal(0.0, 2.0))
        head = self.camera_from_table.apply_point(eyes)
        roll = float(self.rng.normal(0.0, 5.0))
        return Observation(keypoints, (float(head[0]), float(head[1]), float(head[2])), yaw, pitch, roll)


def cues_of(obs: Observation, table_from_camera: Transform) -> Tuple[Optional[Ray], Optional[Ray]]:
    """The gaze and pointing rays of one frame in the table frame (None where an adapter refuses
    the detections, e.g. a missing wrist)."""
    try:
        gaze: Optional[Ray] = gaze_ray_from_head_pose(obs.head, obs.yaw, obs.pitch, obs.roll).transformed(table_from_camera)
    except ValueError:
        gaze = None
    try:
        pointing: Optional[Ray] = pointing_ray(obs.keypoints).transformed(table_from_camera)
    except ValueError:
        pointing = None
    return gaze, pointing


def describe(ref: Any, labels: Dict[int, str]) -> str:
    what = ref.state
    if ref.object_id is not None:
        what += f" object {ref.object_id} ({labels.get(ref.object_id, '')})"
    elif ref.candidate_id is not None:
        what += f" candidate {ref.candidate_id}"
    return (
        f"referent: tick {ref.tick} person {ref.person_id} {what} confidence {ref.confidence:.2f} "
        f"ambiguity {ref.ambiguity:.2f} peak ({ref.peak[0]:.2f}, {ref.peak[1]:.2f})"
    )


def run(prefix: str, duration: float, targets: List[int], secs_per_object: float, rate_hz: float, seed: int) -> int:
    table_from_camera = camera_on_the_far_side()
    person = SyntheticPerson(table_from_camera, seed=seed)
    by_id = {o[0]: o for o in OBJECTS}
    labels = {o[0]: o[4] for o in OBJECTS}
    recognized: List[int] = []
    with orr.Client(prefix, node_name="perception-publisher") as client:
        client.set_objects(OBJECTS)
        try:
            client.wait_for_daemon(timeout=2.0)
        except TimeoutError as e:
            print(f"perception_publisher: {e}; publishing anyway", flush=True)
        period = 1.0 / rate_hz
        start = time.monotonic()
        next_frame = start
        last: Optional[Tuple[str, Optional[int]]] = None
        last_objects = start
        while True:
            now = time.monotonic()
            elapsed = now - start
            if elapsed >= duration:
                break
            if now - last_objects >= 1.0:  # perception re-publishes what it sees
                client.set_objects(OBJECTS)
                last_objects = now
            target_id = targets[int(elapsed // secs_per_object) % len(targets)]
            _, tx, ty, _, _ = by_id[target_id]
            gaze, pointing = cues_of(person.observe((tx, ty)), table_from_camera)
            if gaze is not None:
                client.gaze_ray(*gaze, confidence=0.8)
            if pointing is not None:
                client.pointing_ray(*pointing, confidence=0.9)
            for ref in client.referents(timeout=0.0):
                key = (ref.state, ref.object_id if ref.object_id is not None else ref.candidate_id)
                if key != last:
                    print(describe(ref, labels), flush=True)
                    last = key
                if ref.state == "recognized" and ref.object_id is not None and ref.object_id not in recognized:
                    recognized.append(ref.object_id)
            next_frame += period
            time.sleep(max(0.0, next_frame - time.monotonic()))
        time.sleep(0.2)  # let the daemon read the last samples before they go away with the client
    names = ", ".join(f"{i} ({labels[i]})" for i in recognized) or "nothing"
    print(f"perception_publisher: recognized {names}", flush=True)
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    parser.add_argument("--service-prefix", default="orr", help="the daemon's service prefix (default orr)")
    parser.add_argument("--duration", type=float, default=20.0, help="seconds to run (default 20)")
    parser.add_argument("--synthetic", action="store_true", default=True, help="simulated detections (the default; no camera source in this example)")
    parser.add_argument("--targets", default="1,2,3", help="object ids the person refers to in turn (default 1,2,3)")
    parser.add_argument("--secs-per-object", type=float, default=5.0, help="seconds per target (default 5)")
    parser.add_argument("--rate", type=float, default=10.0, help="camera frames per second (default 10)")
    parser.add_argument("--seed", type=int, default=7, help="seed of the simulated detector noise")
    args = parser.parse_args(argv)
    try:
        targets = [int(t) for t in args.targets.split(",")]
    except ValueError:
        parser.error(f"--targets is a comma-separated list of object ids, got {args.targets!r}")
    unknown = [t for t in targets if t not in {o[0] for o in OBJECTS}]
    if unknown:
        parser.error(f"--targets {unknown} are not among the objects {[o[0] for o in OBJECTS]}")
    for name in ("duration", "secs_per_object", "rate"):
        value = getattr(args, name)
        if not (math.isfinite(value) and value > 0):
            parser.error(f"--{name.replace('_', '-')} must be > 0, got {value}")

    def stop(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, stop)
    try:
        return run(args.service_prefix, args.duration, targets, args.secs_per_object, args.rate, args.seed)
    except KeyboardInterrupt:
        return 0


if __name__ == "__main__":
    sys.exit(main())
