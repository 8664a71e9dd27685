"""``python -m orr.ros``: the ROS 1 bridge node ``orr_bridge`` (see ``orr.ros`` and docs/ROS.md)."""

import sys

from orr.ros import main

sys.exit(main())
