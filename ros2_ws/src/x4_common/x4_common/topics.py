# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""
The graph's topics, their message types and QoS classes: one table (no rclpy needed).

Names are absolute (nodes in the root namespace).  QoS classes (x4_common/ros_qos.py):

* ``exchange``: data the emulated hardware exchanges (lockstep waits on it): reliable,
  keep-last 1000, transient-local publishers, so a subscriber that matches late still
  gets all of it.  Subscribers are transient-local in lockstep (same reason) and
  volatile in real time, so they also accept volatile publishers (``ros2 bag play`` of
  another bag, ``ros2 topic pub``).
* ``clock``: /clock, reliable, volatile, keep-last 10: what rclpy's time source (best
  effort, depth 1) and rosbag2's ``--clock`` expect; no history for late joiners.
* ``status``: diagnostics and other monitoring, reliable, volatile, keep-last 10.
* ``input``: commands from outside the graph (pilot sticks, external wrench): reliable,
  volatile, keep-last 10, like any ``ros2 topic pub``.
"""
# Publisher profile of each class: all reliable, keep-last.
PROFILES = {'exchange': {'depth': 1000, 'durability': 'transient_local'},
            'clock': {'depth': 10, 'durability': 'volatile'},
            'status': {'depth': 10, 'durability': 'volatile'},
            'input': {'depth': 10, 'durability': 'volatile'}}
# name: (type, QoS class, publishing node or None for outside input)
TOPICS = {
    '/clock': ('rosgraph_msgs/msg/Clock', 'clock', 'x4_sim'),
    '/x4/truth/odom': ('nav_msgs/msg/Odometry', 'exchange', 'x4_sim'),
    '/x4/imu': ('sensor_msgs/msg/Imu', 'exchange', 'x4_sim'),
    '/x4/motors': ('sensor_msgs/msg/JointState', 'exchange', 'x4_rc_bridge'),
    '/x4/disturbance': ('geometry_msgs/msg/WrenchStamped', 'exchange', 'x4_sim'),
    '/x4/polhemus/pose': ('geometry_msgs/msg/PoseStamped', 'exchange', 'x4_polhemus'),
    '/x4/polhemus/rx': ('sensor_msgs/msg/TimeReference', 'exchange', 'x4_polhemus'),
    '/x4/polhemus/diagnostics': ('diagnostic_msgs/msg/DiagnosticArray', 'status',
                                 'x4_polhemus'),
    '/x4/pc/channels': ('sensor_msgs/msg/Joy', 'exchange', 'x4_controller'),
    '/x4/pc/diagnostics': ('diagnostic_msgs/msg/DiagnosticArray', 'status', 'x4_controller'),
    '/x4/pilot/sticks': ('sensor_msgs/msg/Joy', 'input', None),
    '/x4/rc/frame': ('sensor_msgs/msg/Joy', 'exchange', 'x4_rc_bridge'),
    '/x4/rc/diagnostics': ('diagnostic_msgs/msg/DiagnosticArray', 'status', 'x4_rc_bridge'),
    '/x4/external_wrench': ('geometry_msgs/msg/WrenchStamped', 'input', None),
}
# The graph's node names, by launcher key (x4_tools/launcher.py).
NODES = {'sim': 'x4_sim', 'polhemus': 'x4_polhemus', 'controller': 'x4_controller',
         'rc_bridge': 'x4_rc_bridge'}
RECORDED = [t for t in TOPICS if t != '/x4/external_wrench']


def type_of(topic):
    """Message type 'pkg/msg/Type' of a graph topic (KeyError if not one)."""
    return TOPICS[topic][0]


def qos_class(topic):
    """Return the QoS class of a topic; topics outside the table are 'input'."""
    return TOPICS[topic][1] if topic in TOPICS else 'input'
