# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""Soak benchmark (not in CI): 1 h of simulated time in lockstep, watched as it runs.

Runs scenarios/hover_ns.yaml for --duration simulated seconds (default 3600) and, every
--every simulated seconds (default 600), prints per node its resident memory, its open
files and the messages it has published so far (from the spools' status files), then
the final published and recorded counts from the run's summary.
Usage: python bench/soak.py [--duration 3600] [--every 600] [--out DIR]
"""
import argparse
import json
import os
from pathlib import Path
import subprocess
import sys
import tempfile
import time

import yaml

ROOT = Path(__file__).resolve().parents[1]


def _proc(pid):
    try:
        rss = next(int(line.split()[1]) for line in open(f'/proc/{pid}/status')
                   if line.startswith('VmRSS'))
        return rss / 1024, len(os.listdir(f'/proc/{pid}/fd'))
    except (OSError, StopIteration):
        return float('nan'), 0


def _nodes(out):
    r = subprocess.run(['pgrep', '-f', f'params-file {out}'], capture_output=True, text=True)
    pids = {}
    for pid in r.stdout.split():
        try:
            cmd = open(f'/proc/{pid}/cmdline').read().split('\0')
        except OSError:
            continue
        exe = [c for c in cmd if '/lib/x4_' in c]
        if exe and 'python' in cmd[0] and '-c' not in cmd:
            pids[Path(exe[0]).name] = int(pid)
    return pids


def _sim_s(out):
    try:
        return json.loads((out / 'spool' / 'x4_sim.x4spool.status.json').read_text())
    except (OSError, ValueError):
        return None


def main():
    """Run, watch, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--duration', type=float, default=3600.0)
    ap.add_argument('--every', type=float, default=600.0)
    ap.add_argument('--out', help='run directory (default: a temporary one)')
    a = ap.parse_args()
    tmp = None if a.out else tempfile.TemporaryDirectory()
    out = Path(a.out or tmp.name) / 'soak'
    t0 = time.monotonic()
    p = subprocess.Popen([sys.executable, '-m', 'x4_tools.run', str(ROOT / 'scenarios' /
                          'hover_ns.yaml'), '--out', str(out), '--quiet', '--no-plot',
                          '--duration', str(a.duration), '--force'], cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    next_mark = a.every
    while p.poll() is None:
        time.sleep(0.5)
        st = _sim_s(out)
        if st is None:
            continue
        sim_s = st['published'].get('/clock', 0) * 0.1      # lockstep /clock every 0.1 s
        if sim_s + 1e-9 >= next_mark:
            next_mark += a.every
            line = [f'sim {sim_s:6.0f} s  wall {time.monotonic() - t0:6.0f} s']
            for name, pid in sorted(_nodes(out).items()):
                rss, fds = _proc(pid)
                line.append(f'{name}: {rss:6.1f} MiB {fds:3d} fds')
            counts = {}
            for f in sorted((out / 'spool').glob('*.status.json')):
                try:
                    counts.update(json.loads(f.read_text())['published'])
                except (OSError, ValueError):
                    pass
            line.append(f'published so far {sum(counts.values())}')
            print('  |  '.join(line), flush=True)
    log = p.stdout.read()
    print(log.strip().splitlines()[-1] if log.strip() else '(no output)')
    s = yaml.safe_load((out / 'summary.yaml').read_text())
    pub = sum(c['published'] or 0 for c in s['topics'].values())
    rec = sum(c['recorded'] for c in s['topics'].values())
    print(f"exit {p.returncode}; {s['sim_time_s']:.0f} s simulated in {s['wall_time_s']:.0f} s "
          f"wall ({s['real_time_factor']:.1f}x); published {pub}, recorded {rec}, lost "
          f"{len(s['lost'])} topics; bag {(out / 'bag' / 'bag.mcap').stat().st_size / 2**20:.0f}"
          f' MiB; total {time.monotonic() - t0:.0f} s')
    if tmp:
        tmp.cleanup()
    return p.returncode


if __name__ == '__main__':
    sys.exit(main())
