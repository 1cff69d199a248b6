# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""Start the four nodes of a scenario as processes over real DDS and record the run.

Each node runs from the colcon install tree exactly as ``ros2 run <pkg> <exe>`` would
start it (``lib/<pkg>/<exe>`` found through AMENT_PREFIX_PATH), in its own process
group, with a parameters file written for the run.  This process records every topic
to a rosbag2 MCAP bag (recorder.py), prints progress (simulated time against the
scenario's duration and the real-time factor), stops the run when the simulated clock
reaches the duration, and on Ctrl-C or when a node dies stops every process and still
finalizes the bag.
"""
import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import time

import yaml

from x4_tools.recorder import Recorder
from x4_tools.scenario import node_params

REPO = Path(__file__).resolve().parents[1]
EXECUTABLES = {   # node key -> (package, executable, ROS node name)
    'polhemus': ('x4_polhemus_emu', 'polhemus_node', 'x4_polhemus'),
    'controller': ('x4_control', 'controller_node', 'x4_controller'),
    'rc_bridge': ('x4_rc_bridge', 'rc_bridge_node', 'x4_rc_bridge'),
    'sim': ('x4_sim', 'sim_node', 'x4_sim'),
}
# Scheduling: the recorder has slack (it only writes to disk), so in lockstep it runs
# under SCHED_IDLE and never delays the graph's exchanges.  The tracker and the PC do
# not get this: the radio may need a PC command 13 ms of simulated time after the truth
# sample it comes from, i.e. within about one onboard period, so they are on the
# critical path once per sample (measured: SCHED_IDLE for them halved the speed).


def _background():
    """Lower the calling process to SCHED_IDLE (Linux); nice 10 elsewhere."""
    try:
        os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))
    except (AttributeError, OSError):
        os.nice(10)
# Lockstep start: the plant waits for these subscriber counts (the peer + the recorder).
WAIT_TOPICS = ['/x4/imu:2', '/x4/truth/odom:2']


class RunError(RuntimeError):
    """The run could not start or a node died; the message says which and why."""


def find_executable(pkg, exe):
    """lib/<pkg>/<exe> on AMENT_PREFIX_PATH, else in ros2_ws/install (like ros2 run)."""
    prefixes = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    prefixes.append(str(REPO / 'ros2_ws' / 'install' / pkg))
    for prefix in prefixes:
        path = Path(prefix) / 'lib' / pkg / exe
        if path.is_file() and os.access(path, os.X_OK):
            return path
    raise RunError(f'executable {exe} of package {pkg} not found: build the workspace '
                   '(scripts/setup.sh) and source ros2_ws/install/setup.bash')


def _child_env():
    env = dict(os.environ)
    env.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    install = REPO / 'ros2_ws' / 'install'
    paths = [str(p / 'lib' / f'python{sys.version_info[0]}.{sys.version_info[1]}'
                 / 'site-packages') for p in sorted(install.glob('x4_*'))]
    env['PYTHONPATH'] = os.pathsep.join(paths + [env.get('PYTHONPATH', '')])
    env['AMENT_PREFIX_PATH'] = os.pathsep.join(
        [str(p) for p in sorted(install.glob('x4_*'))] + [env.get('AMENT_PREFIX_PATH', '')])
    return env


class Run:
    """One scenario run: processes, recorder, progress, clean stop."""

    def __init__(self, sc, out_dir, quiet=False):
        self.sc = sc
        self.out = Path(out_dir)
        self.quiet = quiet
        self.procs = {}
        self.logs = {}
        self.stop_reason = None

    def _write_params(self):
        params = node_params(self.sc, WAIT_TOPICS, out_dir=self.out.resolve())
        pdir = self.out / 'params'
        pdir.mkdir(parents=True, exist_ok=True)
        files = {}
        for key, p in params.items():
            name = EXECUTABLES[key][2]
            files[key] = pdir / f'{key}.yaml'
            files[key].write_text(yaml.safe_dump({name: {'ros__parameters': p}},
                                                 sort_keys=True))
        return files

    def _start(self, key, pfile):
        pkg, exe, _ = EXECUTABLES[key]
        log = open(self.out / 'logs' / f'{key}.log', 'w')
        self.logs[key] = log
        self.procs[key] = subprocess.Popen(
            [str(find_executable(pkg, exe)), '--ros-args', '--params-file', str(pfile)],
            stdout=log, stderr=subprocess.STDOUT, env=_child_env(), process_group=0)

    def _dead(self):
        for key, p in self.procs.items():
            if p.poll() is not None:
                return key, p.returncode
        return None

    def _tail(self, key, n=8):
        self.logs[key].flush()
        lines = (self.out / 'logs' / f'{key}.log').read_text().splitlines()
        return '\n'.join('    ' + x for x in lines[-n:])

    def stop(self):
        """SIGINT every child (sim first), then SIGKILL what is left after 5 s."""
        for key in ('sim', 'polhemus', 'controller', 'rc_bridge'):
            p = self.procs.get(key)
            if p is not None and p.poll() is None:
                os.killpg(p.pid, signal.SIGINT)
        deadline = time.monotonic() + 5.0
        for p in self.procs.values():
            try:
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        for log in self.logs.values():
            log.close()

    def execute(self):
        """Run to the end; return a summary dict. Raises RunError if a node dies."""
        import rclpy
        from x4_common.ros_run import make_executor
        bag = self.out
        if bag.exists():
            shutil.rmtree(bag)
        (self.out / 'logs').mkdir(parents=True)
        files = self._write_params()
        rclpy.init(args=['--ros-args', '-p', 'use_sim_time:=true'])
        node = rclpy.create_node('x4_launcher')
        recorder = Recorder(node, bag / 'bag')
        executor = make_executor()
        executor.add_node(node)
        old = signal.signal(signal.SIGINT, self._on_sigint)
        t_wall0 = time.monotonic()
        summary = {}
        try:
            for key in ('polhemus', 'controller', 'rc_bridge'):
                self._start(key, files[key])
            self._wait_nodes(node, executor, ['x4_polhemus', 'x4_controller', 'x4_rc_bridge'])
            self._start('sim', files['sim'])
            if self.sc['mode'] == 'lockstep':
                _background()           # the recorder too (this process)
            summary = self._monitor(executor, recorder, t_wall0)
        finally:
            signal.signal(signal.SIGINT, old)
            self.stop()
            t_end = time.monotonic() + 0.3
            while time.monotonic() < t_end:      # drain what is in flight
                executor.spin_once(timeout_sec=0.05)
            recorder.close()
            node.destroy_node()
            rclpy.try_shutdown()
        summary.update(messages=recorder.count, bag=str(bag / 'bag'))
        return summary

    def _on_sigint(self, *_):
        self.stop_reason = 'interrupted (Ctrl-C)'

    def _wait_nodes(self, node, executor, names, timeout=30.0):
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout:
            executor.spin_once(timeout_sec=0.05)
            dead = self._dead()
            if dead:
                raise RunError(f'node {dead[0]} exited with code {dead[1]} at start-up:\n'
                               + self._tail(dead[0]))
            if self.stop_reason:
                raise RunError(self.stop_reason)
            if set(names) <= set(node.get_node_names()):
                return
        raise RunError(f'nodes {names} did not appear within {timeout} s')

    def _monitor(self, executor, recorder, t_wall0):
        end_ns = int(round(self.sc['duration_s'] * 1e9))
        t_start, sim0, t_first = None, 0, None
        # Real time: a late recorder gets the /clock history at once; measure from 0.5 s
        # later.  Lockstep: the plant starts only once the recorder is subscribed.
        skip = 0.0 if self.sc['mode'] == 'lockstep' else 0.5
        last_print = 0.0
        while True:
            executor.spin_once(timeout_sec=0.05)
            now = time.monotonic()
            sim_ns = recorder.clock_ns
            if t_first is None and sim_ns > 0:
                t_first = now             # measure from 0.5 s later: any /clock history
            if t_start is None and sim_ns > 0 and now - t_first >= skip:  # has arrived
                t_start, sim0 = now, sim_ns
            if now - last_print > 0.5 or sim_ns >= end_ns:
                last_print = now
                self._progress(sim_ns, sim_ns - sim0, end_ns, now - (t_start or now))
            if sim_ns >= end_ns:
                self._quiesce(executor, recorder)
                break
            if self.stop_reason:
                print(f'\n{self.stop_reason}: stopping, the bag is kept', flush=True)
                break
            dead = self._dead()
            if dead:
                self.stop_reason = f'node {dead[0]} died (exit code {dead[1]})'
                print(f'\n{self.stop_reason}; last lines of its log:\n{self._tail(dead[0])}',
                      flush=True)
                break
        wall = now - (t_start or now)
        if not self.quiet:
            print(flush=True)
        return {'sim_time_s': sim_ns / 1e9, 'measured_sim_s': (sim_ns - sim0) / 1e9,
                'wall_time_s': wall,
                'real_time_factor': (sim_ns - sim0) / 1e9 / wall if wall > 0 else 0.0,
                'stopped': self.stop_reason, 'total_wall_s': now - t_wall0}

    @staticmethod
    def _quiesce(executor, recorder, quiet_s=0.5, limit_s=10.0):
        """Let the last answers in flight arrive: until no message for quiet_s."""
        t0 = last = time.monotonic()
        seen = recorder.seq
        while time.monotonic() - last < quiet_s and time.monotonic() - t0 < limit_s:
            executor.spin_once(timeout_sec=0.05)
            if recorder.seq != seen:
                seen, last = recorder.seq, time.monotonic()

    def _progress(self, sim_ns, advanced_ns, end_ns, wall):
        if self.quiet:
            return
        rtf = advanced_ns / 1e9 / wall if wall > 0 else 0.0
        frac = min(1.0, sim_ns / end_ns)
        bar = '#' * int(30 * frac) + '.' * (30 - int(30 * frac))
        line = (f'  [{bar}] sim {sim_ns / 1e9:7.2f} / {end_ns / 1e9:.2f} s   '
                f'real-time factor {rtf:5.1f}x')
        if sys.stdout.isatty():
            print('\r' + line, end='', flush=True)
        elif int(10 * frac) != getattr(self, '_decile', -1):      # a log: one line per 10 %
            self._decile = int(10 * frac)
            print(line, flush=True)
