# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""
Publishers and subscriptions that also spool (x4_common/spool.py), for lossless runs.

When the environment variable ``X4_SPOOL_DIR`` names a directory (the launcher sets it
for the nodes of a run), every message a node publishes through ``create_publisher``
is serialized once, published raw and appended to ``<dir>/<node name>.x4spool``; every
message a subscription made with ``create_subscription`` takes is counted.  Without the
variable (``ros2 run``) these are rclpy's own publisher and subscription: no cost.
``ros_run.run`` flushes the spool when the node is idle and closes it (trailer with the
final counts) on any exit, Ctrl-C, SIGTERM and the launcher's death included.

Topics whose publisher has no spool (an external controller, docs/ARCHITECTURE.md "Bring
your own PC program") are recorded by their consumer instead: for the topics listed in
``X4_SPOOL_TAKEN`` (comma-separated, set by the launcher for that one consumer), a
subscription made with ``create_subscription`` takes the raw CDR bytes, appends them to
the spool as they are taken (``SpoolWriter.write_taken``) and hands the deserialized
message to the callback.

Fast paths (docs/ARCHITECTURE.md "What a lockstep second costs"): ``publish`` also takes
the CDR bytes themselves (x4_common/cdr.py encoders, as rclpy's own publisher does), and
``create_subscription(..., fast=(decode, fast_callback))`` takes raw bytes, reads the few
fields the node uses with a cdr.py decoder and calls ``fast_callback(*fields)``; bytes
the decoder cannot read exactly (another encoding, a foreign serializer's padding) go
through rclpy's deserialization to the ordinary ``callback``, and bytes nobody can read
are dropped with a rate-limited error.
"""
import os
from pathlib import Path
import struct
import time

from rclpy.serialization import deserialize_message, serialize_message

from x4_common.ros_qos import publisher_qos, subscription_qos
from x4_common.spool import SpoolWriter, SUFFIX, TAKEN_ENV

SPOOL_ENV = 'X4_SPOOL_DIR'
_SPOOLS = {}        # node name -> SpoolWriter
UNREADABLE_LOG_S = 5.0   # at most one 'dropped an unreadable message' log per topic [s]


def type_name(msg_type):
    """'pkg/msg/Type' of an rclpy message class."""
    return f"{msg_type.__module__.split('.')[0]}/msg/{msg_type.__name__}"


def spool_of(node):
    """Return the node's SpoolWriter, or None when spooling is off."""
    name = node.get_name()
    if name in _SPOOLS:
        return _SPOOLS[name]
    directory = os.environ.get(SPOOL_ENV)
    if not directory:
        return None
    _SPOOLS[name] = SpoolWriter(Path(directory) / f'{name}{SUFFIX}')
    return _SPOOLS[name]


class SpoolingPublisher:
    """An rclpy publisher whose every message is also appended to the node's spool."""

    def __init__(self, pub, spool, msg_type):
        self.pub = pub
        self.spool = spool
        self.topic = pub.topic_name
        self.tid = spool.topic_id(self.topic, type_name(msg_type))

    def publish(self, msg):
        """Serialize once (or take CDR bytes as they are); spool and publish the same bytes."""
        data = msg if isinstance(msg, bytes) else serialize_message(msg)
        self.spool.write(self.tid, self.topic, data)
        self.pub.publish(data)

    def __getattr__(self, name):
        return getattr(self.pub, name)


def _resolved(node, topic):
    return node.resolve_topic_name(topic)


def _lockstep(node):
    return node.has_parameter('lockstep') and bool(node.get_parameter('lockstep').value)


def create_publisher(node, msg_type, topic, qos=None):
    """node.create_publisher with the topic's QoS (ros_qos), spooled if X4_SPOOL_DIR is set."""
    if qos is None:
        qos = publisher_qos(_resolved(node, topic))
    pub = node.create_publisher(msg_type, topic, qos)
    spool = spool_of(node)
    return pub if spool is None else SpoolingPublisher(pub, spool, msg_type)


def create_subscription(node, msg_type, topic, callback, qos=None, fast=None):
    """
    node.create_subscription with the topic's QoS, counting what it takes when spooling.

    The QoS (ros_qos.subscription_qos) depends on the node's ``lockstep`` parameter.
    ``fast=(decode, fast_callback)``: a raw subscription read by a cdr.py decoder (module
    docstring); ``callback`` then only sees messages the decoder could not read.
    """
    if qos is None:
        qos = subscription_qos(_resolved(node, topic), _lockstep(node))
    spool = spool_of(node)
    resolved = _resolved(node, topic)
    if spool is not None and resolved in os.environ.get(TAKEN_ENV, '').split(','):
        return _recording_subscription(node, spool, msg_type, resolved, callback, qos, fast)
    if fast is None and spool is None:
        return node.create_subscription(msg_type, topic, callback, qos)   # plain rclpy
    take = _taker(node, msg_type, resolved, callback, fast)
    if spool is not None:
        spool.received.setdefault(resolved, 0)
        plain = take

        def take(data):
            spool.count_received(resolved)
            plain(data)
    return node.create_subscription(msg_type, topic, take, qos, raw=True)


def _taker(node, msg_type, topic, callback, fast):
    """Return the raw callback: fast decode, else rclpy deserialization, else drop (logged)."""
    decode, fast_callback = fast or (None, None)
    dropped = [0, -UNREADABLE_LOG_S]        # count, monotonic time of the last log

    def take(data):
        if decode is not None:
            try:
                fields = decode(data)
            except (ValueError, struct.error, UnicodeDecodeError):
                pass                        # not this layout: rclpy reads it
            else:
                fast_callback(*fields)
                return
        try:
            msg = deserialize_message(data, msg_type)
        except Exception as e:      # noqa: B902 - rclpy raises several kinds
            dropped[0] += 1
            if time.monotonic() - dropped[1] >= UNREADABLE_LOG_S:
                dropped[1] = time.monotonic()
                node.get_logger().error(
                    f'dropped an unreadable {type_name(msg_type)} on {topic} '
                    f'({len(data)} bytes: {e}); {dropped[0]} dropped so far')
            return
        callback(msg)
    return take


def _recording_subscription(node, spool, msg_type, topic, callback, qos, fast=None):
    """Return a raw subscription that spools what it takes, then calls back with the message."""
    tid = spool.topic_id(topic, type_name(msg_type), published=False)
    take = _taker(node, msg_type, topic, callback, fast)

    def recorded(data):
        spool.write_taken(tid, topic, data)
        spool.count_received(topic)
        take(data)
    sub = node.create_subscription(msg_type, topic, recorded, qos, raw=True)
    spool.received.setdefault(topic, 0)
    return sub


def flush_all():
    """Flush every open spool (called when the node is idle)."""
    for s in _SPOOLS.values():
        s.flush()


def close_all():
    """Close every spool with its trailer (idempotent)."""
    for s in _SPOOLS.values():
        s.close()
