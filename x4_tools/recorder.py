# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""The graph's topics, and the DDS side of a launcher run's recording.

A run's messages are recorded by their publishers (spools, x4_common/spool.py) and
merged into the bag by x4_tools/bagmerge.py.  ``Recorder`` here subscribes over DDS
only to what no node of the run spools (``/x4/pilot/sticks`` from an outside pilot, say),
raw and without deserializing, and follows ``/clock`` for the launcher's progress.  Its
log times are the messages' own stamps, as for the spooled topics.
"""
from x4_common.ros_qos import GRAPH_QOS as QOS
from x4_common.spool import cdr_stamp_ns  # noqa: F401  (re-exported for the tools)

# The graph's topics and types (docs/ARCHITECTURE.md).
TOPICS = {
    '/clock': 'rosgraph_msgs/msg/Clock',
    '/x4/truth/odom': 'nav_msgs/msg/Odometry',
    '/x4/imu': 'sensor_msgs/msg/Imu',
    '/x4/motors': 'sensor_msgs/msg/JointState',
    '/x4/disturbance': 'geometry_msgs/msg/WrenchStamped',
    '/x4/polhemus/pose': 'geometry_msgs/msg/PoseStamped',
    '/x4/polhemus/rx': 'sensor_msgs/msg/TimeReference',
    '/x4/polhemus/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
    '/x4/pc/channels': 'sensor_msgs/msg/Joy',
    '/x4/pc/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
    '/x4/pilot/sticks': 'sensor_msgs/msg/Joy',
    '/x4/rc/frame': 'sensor_msgs/msg/Joy',
    '/x4/rc/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
}


def load_type(name):
    """The rclpy message class of 'pkg/msg/Type' without rosidl_runtime_py."""
    import importlib
    pkg, _, typ = name.split('/')
    return getattr(importlib.import_module(f'{pkg}.msg'), typ)


class Recorder:
    """Follow /clock; collect (topic, log time, CDR bytes) of ``topics`` over DDS."""

    def __init__(self, node, topics=()):
        self.messages = []
        self.clock_ns = 0
        self.subs = [node.create_subscription(load_type(TOPICS[t]), t, self._cb(t), QOS,
                                              raw=True) for t in topics]
        self.subs.append(node.create_subscription(load_type(TOPICS['/clock']), '/clock',
                                                  self._on_clock, QOS, raw=True))

    def _on_clock(self, data):
        self.clock_ns = max(self.clock_ns, cdr_stamp_ns(data))

    def _cb(self, topic):
        def on_msg(data):
            self.messages.append((topic, cdr_stamp_ns(data), bytes(data)))
        return on_msg
