"""Frames per second of the front end at 640x480 (``python -m orr.perception bench``)."""

from __future__ import annotations

import importlib
import os
import time
from pathlib import Path
from typing import Any, Callable, Optional

from orr.adapters import Transform
from orr.perception._deps import PerceptionError, cv2
from orr.perception.camera import Intrinsics
from orr.perception.frontend import FrontEnd

__all__ = ["run_bench"]

WIDTH_PX, HEIGHT_PX = 640, 480


def _astronaut_bgr() -> Any:
    try:
        data: Any = importlib.import_module("skimage.data")
    except ImportError:
        raise PerceptionError(
            "the default bench image is scikit-image's astronaut: pip install scikit-image, or pass --image"
        ) from None
    return cv2().cvtColor(data.astronaut(), cv2().COLOR_RGB2BGR)


def _fps(frames: int, work: Callable[[], object]) -> float:
    work()  # warm-up: graph start, first detection
    start = time.perf_counter()
    for _ in range(frames):
        work()
    return frames / (time.perf_counter() - start)


def run_bench(*, frames: int = 50, image: Optional[Path] = None) -> str:
    """Times ``FrontEnd.process`` (Pose, FaceMesh, PnP, rays) on one image scaled to 640x480, in video
    (tracking) mode and in still-image mode (detection on every frame); returns a report."""
    if frames < 1:
        raise ValueError(f"frames must be >= 1, got {frames}")
    if image is None:
        bgr = _astronaut_bgr()
    else:
        bgr = cv2().imread(str(image), cv2().IMREAD_COLOR)
        if bgr is None:
            raise PerceptionError(f"cannot read image {image}")
    bgr = cv2().resize(bgr, (WIDTH_PX, HEIGHT_PX))
    camera = Intrinsics.guess(WIDTH_PX, HEIGHT_PX)
    table_from_camera = Transform.from_rpy(0.0, 0.0, 0.0, (1.0, 0.5, -0.2))
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    lines = [
        f"front end at {WIDTH_PX}x{HEIGHT_PX}, {frames} frames after one warm-up frame, "
        f"{os.cpu_count()} CPUs, 1-minute load {load:.1f} before the run:"
    ]
    for mode, static in (("video (tracking)", False), ("still images (detect every frame)", True)):
        with FrontEnd(camera, table_from_camera, static_images=static) as front:
            people = front.process(bgr)
            fps = _fps(frames, lambda: front.process(bgr))
        lines.append(
            f"  {mode}: {fps:.1f} frames per second ({1000.0 / fps:.1f} ms per frame), {len(people)} person(s)"
        )
    return "\n".join(lines)
