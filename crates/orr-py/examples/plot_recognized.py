"""A picture of a recognised reference, from a running ``orr-daemon``: the simulated person of
``perception_publisher.py`` looks and points at one object until the daemon recognises it; the
published field, the objects, the current gaze and pointing hit points and the referent go into a
PNG with ``orr.plot`` (the picture in the README: ``docs/img/recognized.png``).

Run::

    orr-daemon run --service-prefix orr &
    python examples/plot_recognized.py --service-prefix orr --target 2 --out docs/img/recognized.png
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import List, Optional, Tuple

import orr
import orr.plot
from perception_publisher import OBJECTS, SyntheticPerson, camera_on_the_far_side, cues_of


def run(prefix: str, target: int, out: str, timeout: float, settle_ticks: int) -> int:
    table_from_camera = camera_on_the_far_side()
    person = SyntheticPerson(table_from_camera, seed=3)
    x, y = next((o[1], o[2]) for o in OBJECTS if o[0] == target)
    with orr.Client(prefix, node_name="plot-recognized") as client:
        client.set_objects(OBJECTS)
        client.wait_for_daemon(timeout=5.0)
        deadline = time.monotonic() + timeout
        hits: List[Tuple[float, float, str]] = []
        recognized_at: Optional[int] = None
        referent = None
        while time.monotonic() < deadline:
            gaze, pointing = cues_of(person.observe((x, y)), table_from_camera)
            current: List[Tuple[float, float, str]] = []
            for ray, kind, send in ((gaze, "gaze", client.gaze_ray), (pointing, "pointing", client.pointing_ray)):
                hit = None if ray is None else ray.hit_table()
                if ray is not None and hit is not None:
                    send(*ray)
                    current.append((hit[0], hit[1], kind))
            hits = current or hits
            time.sleep(0.1)  # the camera's frame period
            for ref in client.referents(timeout=0.0, person_id=0):  # what has arrived meanwhile
                referent = ref
                if ref.state == "recognized" and ref.object_id == target:
                    recognized_at = ref.tick if recognized_at is None else recognized_at
                else:
                    recognized_at = None
            if recognized_at is not None and referent is not None and referent.tick >= recognized_at + settle_ticks:
                break
        else:
            print(f"plot_recognized: object {target} was not recognised within {timeout:g} s", file=sys.stderr)
            return 1
        assert referent is not None
        field = None
        while time.monotonic() < deadline + 2.0:
            field = client.latest_field(timeout=1.0)
            if field is not None and field[0].tick >= referent.tick:
                break
        if field is None:
            print("plot_recognized: the daemon published no field (field_rate_hz = 0?)", file=sys.stderr)
            return 1
    orr.plot.save_png(out, field, objects=OBJECTS, hits=hits, referent=referent)
    print(f"plot_recognized: {referent} -> {out}")
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    parser.add_argument("--service-prefix", default="orr", help="the daemon's service prefix (default orr)")
    parser.add_argument("--target", type=int, default=2, help="the object the person refers to (default 2)")
    parser.add_argument("--out", default="recognized.png", help="the PNG to write")
    parser.add_argument("--timeout", type=float, default=15.0, help="give up after this many seconds")
    parser.add_argument("--settle-ticks", type=int, default=5, help="ticks to wait after the recognition")
    args = parser.parse_args(argv)
    if args.target not in {o[0] for o in OBJECTS}:
        parser.error(f"--target must be one of {[o[0] for o in OBJECTS]}, got {args.target}")
    return run(args.service_prefix, args.target, args.out, args.timeout, args.settle_ticks)


if __name__ == "__main__":
    sys.exit(main())
