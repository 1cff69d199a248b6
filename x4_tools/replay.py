# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""``python -m x4_tools.replay BAG``: play a recorded bag back onto the ROS graph.

Publishes the bag's messages (raw CDR, not re-serialized) on their topics at their log
times, paced by the wall clock times ``--rate``, with the bag's own ``/clock`` so that
nodes started with ``use_sim_time:=true`` follow it.  Use ``--topics`` to replay only
some topics, e.g. the tracker's output to drive a PC alone:

    ros2 run x4_control controller_node --ros-args -p use_sim_time:=true &
    python -m x4_tools.replay bags/hover_ns/bag --topics /clock /x4/polhemus/pose \\
        /x4/polhemus/rx

Each topic is offered with the QoS the bag's metadata records for it (what ``ros2 bag
play`` does on a full ROS 2 install); a topic recorded without one is offered rosbag2's
default (reliable, volatile).  A bag that cannot be read is refused with exit code 2
and the reason.
"""
import argparse
import sys
import time

from x4_tools.bagdata import BagError, offered_qos, raw_messages
from x4_tools.recorder import load_type, TOPICS


def to_rclpy(profiles):
    """The first recorded QoS profile as an rclpy QoSProfile (rosbag2's default if none)."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    if not profiles:
        return QoSProfile(depth=10)
    q = profiles[0]
    keep_all = q.history.name == 'KEEP_ALL'
    return QoSProfile(
        history=HistoryPolicy.KEEP_ALL if keep_all else HistoryPolicy.KEEP_LAST,
        depth=max(1, q.depth),
        reliability=(ReliabilityPolicy.BEST_EFFORT if q.reliability.name == 'BEST_EFFORT'
                     else ReliabilityPolicy.RELIABLE),
        durability=(DurabilityPolicy.TRANSIENT_LOCAL if q.durability.name == 'TRANSIENT_LOCAL'
                    else DurabilityPolicy.VOLATILE))


def main(argv=None):
    """Entry point; returns the exit code."""
    ap = argparse.ArgumentParser(prog='python -m x4_tools.replay', description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('bag', help='rosbag2 directory (metadata.yaml + .mcap)')
    ap.add_argument('--topics', nargs='+', help='topics to replay (default: all)')
    ap.add_argument('--rate', type=float, default=1.0, help='speed factor (default 1)')
    ap.add_argument('--until', type=float, help='stop after this many bag seconds')
    ap.add_argument('--wait', type=float, default=5.0,
                    help='seconds to wait for subscribers before playing (default 5)')
    a = ap.parse_args(argv)
    if not a.rate > 0:
        print(f'error: --rate must be > 0, got {a.rate}', file=sys.stderr)
        return 2
    try:
        msgs = raw_messages(a.bag)
        qos = offered_qos(a.bag)
    except BagError as e:
        print(f'error: {e}', file=sys.stderr)
        return 2
    topics = sorted({t for t, _, _ in msgs})
    wanted = set(a.topics or topics)
    unknown = sorted(wanted - set(topics))
    if unknown:
        print(f'error: not in the bag: {unknown}; it has {topics}', file=sys.stderr)
        return 2
    import rclpy
    rclpy.init()
    node = rclpy.create_node('x4_replay')
    pubs = {t: node.create_publisher(load_type(TOPICS[t]), t, to_rclpy(qos.get(t)))
            for t in wanted if t in TOPICS}
    sent = 0
    try:
        t_end = time.monotonic() + a.wait
        while time.monotonic() < t_end and not all(
                p.get_subscription_count() for p in pubs.values()):
            time.sleep(0.05)
        idle = sorted(t for t, p in pubs.items() if not p.get_subscription_count())
        if idle:
            print(f'note: no subscriber yet on {idle}', file=sys.stderr)
        t0_bag = msgs[0][1] if msgs else 0
        t0_wall = time.monotonic()
        for topic, t_ns, data in msgs:
            if topic not in pubs:
                continue
            if a.until is not None and (t_ns - t0_bag) / 1e9 > a.until:
                break
            delay = (t_ns - t0_bag) / 1e9 / a.rate - (time.monotonic() - t0_wall)
            if delay > 0:
                time.sleep(delay)
            pubs[topic].publish(data)
            sent += 1
        from rclpy.duration import Duration
        for p in pubs.values():                     # deliver before the writers go away
            p.wait_for_all_acked(Duration(seconds=2.0))
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    print(f'replayed {sent} messages on {len(pubs)} topics')
    return 0


if __name__ == '__main__':
    sys.exit(main())
