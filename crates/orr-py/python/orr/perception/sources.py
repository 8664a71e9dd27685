"""Frames from a camera, a video file or a folder of images, and aligned depth images from a folder."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator, List, Optional

import numpy as np
import numpy.typing as npt

from orr.perception._deps import PerceptionError, cv2

__all__ = ["Frame", "DepthFolder", "IMAGE_SUFFIXES", "camera_frames", "image_frames", "video_fps", "video_frames"]

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff")


@dataclass(frozen=True)
class Frame:
    """One BGR frame; ``time_ns`` is the source's clock (video time for files, monotonic for a camera)."""

    index: int
    time_ns: int
    bgr: npt.NDArray[np.uint8]


def camera_frames(index: int, *, width_px: int = 640, height_px: int = 480) -> Iterator[Frame]:
    """Frames from camera ``index`` (``cv2.VideoCapture``), asked for at ``width_px`` x ``height_px``."""
    cv = cv2()
    cap = cv.VideoCapture(index)
    if not cap.isOpened():
        raise PerceptionError(f"no camera at index {index} (cv2.VideoCapture({index}) could not open it)")
    cap.set(cv.CAP_PROP_FRAME_WIDTH, width_px)
    cap.set(cv.CAP_PROP_FRAME_HEIGHT, height_px)
    try:
        n = 0
        while True:
            ok, bgr = cap.read()
            if not ok:
                if n == 0:
                    raise PerceptionError(f"camera {index} opened but delivered no frame")
                return
            yield Frame(n, time.monotonic_ns(), bgr)
            n += 1
    finally:
        cap.release()


def video_fps(path: Path) -> float:
    """A video file's frame rate (``CAP_PROP_FPS``), 10 if the file has none."""
    cap = cv2().VideoCapture(str(path))
    try:
        return float(cap.get(cv2().CAP_PROP_FPS) or 10.0)
    finally:
        cap.release()


def video_frames(path: Path) -> Iterator[Frame]:
    """Frames of a video file, stamped with their video time (``CAP_PROP_FPS``, 10 if the file has none)."""
    if not path.is_file():
        raise PerceptionError(f"video {path} does not exist or is not a file")
    cv = cv2()
    cap = cv.VideoCapture(str(path))
    if not cap.isOpened():
        raise PerceptionError(f"cannot read video {path}: OpenCV could not open it (not a video, or no codec for it)")
    fps = float(cap.get(cv.CAP_PROP_FPS) or 10.0)
    try:
        n = 0
        while True:
            ok, bgr = cap.read()
            if not ok:
                if n == 0:
                    raise PerceptionError(f"cannot read video {path}: no frame could be decoded")
                return
            yield Frame(n, round(n * 1e9 / fps), bgr)
            n += 1
    finally:
        cap.release()


def _listing(folder: Path, what: str, suffixes: tuple[str, ...]) -> List[Path]:
    if not folder.is_dir():
        raise PerceptionError(f"{what} folder {folder} does not exist or is not a folder")
    files = sorted(p for p in folder.iterdir() if p.suffix.lower() in suffixes)
    if not files:
        raise PerceptionError(f"{what} folder {folder} holds no {'/'.join(suffixes)} files")
    return files


def image_frames(folder: Path, *, fps: float = 10.0) -> Iterator[Frame]:
    """The images of a folder in name order, one frame each, ``fps`` frames per second of source time."""
    if not fps > 0:
        raise ValueError(f"fps must be > 0, got {fps}")
    cv = cv2()
    for n, path in enumerate(_listing(folder, "image", IMAGE_SUFFIXES)):
        bgr = cv.imread(str(path), cv.IMREAD_COLOR)
        if bgr is None:
            raise PerceptionError(f"cannot read image {path}")
        yield Frame(n, round(n * 1e9 / fps), bgr)


class DepthFolder:
    """Depth images aligned with the colour frames, one per frame in name order: 16-bit PNGs (usually
    millimetres) or ``.npy`` arrays, in the units ``--depth-scale`` converts to metres."""

    def __init__(self, folder: Path) -> None:
        self._files = _listing(folder, "depth", (".png", ".npy", ".tif", ".tiff"))

    def __len__(self) -> int:
        return len(self._files)

    def get(self, index: int) -> Optional[npt.NDArray[np.generic]]:
        """The depth image of frame ``index``, or None past the last one."""
        if index >= len(self._files):
            return None
        path = self._files[index]
        if path.suffix == ".npy":
            try:
                depth = np.load(path)
            except (OSError, ValueError) as e:
                raise PerceptionError(f"cannot read depth image {path}: {e}") from None
        else:
            depth = cv2().imread(str(path), cv2().IMREAD_UNCHANGED)
            if depth is None:
                raise PerceptionError(f"cannot read depth image {path}")
        if depth.ndim != 2:
            raise PerceptionError(f"depth image {path} must have one channel, got shape {depth.shape}")
        return np.asarray(depth)
