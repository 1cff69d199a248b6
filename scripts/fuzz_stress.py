#!/usr/bin/env python3
# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""Stress run of every fuzz target: ``python scripts/fuzz_stress.py --cases 1000000``.

Runs tests/test_fuzz_*.py with the hypothesis ``stress`` profile (tests/fuzz_profiles.py):
``--cases`` examples in total, shared among the targets by the weights of
fuzz_profiles.TARGETS, in ``--chunks`` pytest processes (bounded memory; chunk i uses
hypothesis seed ``--seed`` + i, so a failure is replayed with that seed and the printed
blob).  Prints per-chunk and total wall time and the rate in cases per second; exits
non-zero if any chunk fails.  Run from the repository root with the venv and the colcon
workspace sourced (scripts/env.sh).
"""
import argparse
import os
from pathlib import Path
import subprocess
import sys
import time

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--cases', type=float, default=1e6, help='examples in total (1e6)')
    ap.add_argument('--chunks', type=int, default=0,
                    help='pytest processes (default: one per 100000 cases)')
    ap.add_argument('--seed', type=int, default=0, help='hypothesis seed of chunk 0')
    ap.add_argument('pytest_args', nargs='*', help='extra pytest arguments (after --)')
    a = ap.parse_args(argv)
    cases = int(a.cases)
    chunks = a.chunks or max(1, -(-cases // 100_000))
    files = sorted(str(p.relative_to(ROOT)) for p in (ROOT / 'tests').glob('test_fuzz_*.py'))
    env = dict(os.environ, X4_FUZZ_PROFILE='stress',
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    t0, failed = time.monotonic(), []
    for i in range(chunks):
        n = cases // chunks + (1 if i < cases % chunks else 0)
        env['X4_FUZZ_CASES'] = str(n)
        cmd = [sys.executable, '-m', 'pytest', '-q',
               f'--hypothesis-seed={a.seed + i}', *files, *a.pytest_args]
        t = time.monotonic()
        rc = subprocess.run(cmd, cwd=ROOT, env=env).returncode
        dt = time.monotonic() - t
        print(f'chunk {i + 1}/{chunks}: {n} cases, seed {a.seed + i}, {dt:.1f} s, '
              f'{n / dt:.0f} cases/s, {"ok" if rc == 0 else f"FAILED (pytest exit {rc})"}',
              flush=True)
        if rc:
            failed.append(i)
    dt = time.monotonic() - t0
    print(f'total: {cases} cases in {dt:.1f} s = {cases / dt:.0f} cases/s; '
          f'{"all chunks passed" if not failed else f"failed chunks: {failed}"}')
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
