# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""The launcher's start-up shim: SCHED_BATCH for lockstep nodes only, inherited by threads.

The shim (x4_tools/launcher.py PDEATHSIG_EXEC) runs between the launcher and each node;
with X4_SCHED_BATCH set (lockstep runs) it switches the process to SCHED_BATCH before
exec, so every thread the node starts (Fast DDS's too) has it, and the variable does
not reach the node.  Without it the policy stays SCHED_OTHER (real time).
"""
import os
import subprocess
import sys

from x4_tools.launcher import BATCH_ENV, PDEATHSIG_EXEC

PROBE = ('import os, sys, threading\n'
         'out = []\n'
         't = threading.Thread(target=lambda: out.append(os.sched_getscheduler(0)))\n'
         't.start(); t.join()\n'
         'print(os.sched_getscheduler(0), out[0], os.environ.get(sys.argv[1]))\n')


def _policies(batch):
    env = dict(os.environ)
    env.pop(BATCH_ENV, None)
    if batch:
        env[BATCH_ENV] = '1'
    r = subprocess.run([sys.executable, '-S', '-c', PDEATHSIG_EXEC, str(os.getpid()),
                        sys.executable, '-c', PROBE, BATCH_ENV],
                       env=env, capture_output=True, text=True, check=True)
    return r.stdout.split()


def test_lockstep_nodes_run_under_sched_batch():
    assert _policies(True) == [str(os.SCHED_BATCH), str(os.SCHED_BATCH), 'None']


def test_real_time_nodes_keep_the_normal_policy():
    assert _policies(False) == [str(os.SCHED_OTHER), str(os.SCHED_OTHER), 'None']
