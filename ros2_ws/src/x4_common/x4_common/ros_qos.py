# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""
QoS per topic, by the class x4_common/topics.py gives it (see there for the reasons).

``publisher_qos(topic)`` and ``subscription_qos(topic, lockstep)`` are what the nodes
use (through x4_common/ros_spool.py).  Bags store the same publisher profiles in their
metadata (x4_tools/bagmerge.py), so that ``ros2 bag play`` offers them.
"""
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from x4_common.topics import PROFILES, qos_class

_DURABILITY = {'transient_local': DurabilityPolicy.TRANSIENT_LOCAL,
               'volatile': DurabilityPolicy.VOLATILE}


def _profile(depth, durability):
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=_DURABILITY[durability])


EXCHANGE_PUB = _profile(**PROFILES['exchange'])
# Former single profile of every topic (a deep transient-local reader for tools).
GRAPH_QOS = EXCHANGE_PUB


def publisher_qos(topic) -> QoSProfile:
    """Return the QoS of a publisher on a graph topic."""
    return _profile(**PROFILES[qos_class(topic)])


def subscription_qos(topic, lockstep=False) -> QoSProfile:
    """Return a subscription QoS: transient-local exchanges in lockstep, else volatile."""
    c = qos_class(topic)
    if c == 'exchange' and not lockstep:
        return _profile(PROFILES[c]['depth'], 'volatile')
    return _profile(**PROFILES[c])
