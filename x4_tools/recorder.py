# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""The graph's topics, and the DDS side of a launcher run's recording.

A run's messages are recorded by their publishers (spools, x4_common/spool.py) and
merged into the bag by x4_tools/bagmerge.py.  ``Recorder`` here subscribes over DDS
only to what no node of the run spools (``/x4/pilot/sticks`` from an outside pilot, say),
raw and without deserializing, and follows ``/clock`` for the launcher's progress.  Its
log times are the messages' own stamps, as for the spooled topics.
"""
from x4_common.ros_qos import subscription_qos
from x4_common.spool import cdr_stamp_ns  # noqa: F401  (re-exported for the tools)
from x4_common.topics import RECORDED, type_of

# The graph's recorded topics and their types (x4_common/topics.py).
TOPICS = {t: type_of(t) for t in RECORDED}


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
        self.subs = [node.create_subscription(load_type(TOPICS[t]), t, self._cb(t),
                                              subscription_qos(t), raw=True) for t in topics]
        self.subs.append(node.create_subscription(load_type(TOPICS['/clock']), '/clock',
                                                  self._on_clock, subscription_qos('/clock'),
                                                  raw=True))

    def _on_clock(self, data):
        self.clock_ns = max(self.clock_ns, cdr_stamp_ns(data))

    def _cb(self, topic):
        def on_msg(data):
            self.messages.append((topic, cdr_stamp_ns(data), bytes(data)))
        return on_msg
