# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""
Stress test of the Fastrak stream parser: ``python -m x4_polhemus_emu.fastrak_fuzz``.

Each case builds a byte stream of good records (random pose, status ' ', 'x' or 'k'),
random garbage, truncated records and replies (S, error), feeds it to a StreamParser in
random splits, and checks (``check_case``) that

* nothing raises and the parser's buffer stays below one candidate's worth of bytes;
* feeding in pieces gives exactly what feeding at once gives;
* in ASCII every good record comes out, in order (extra records may come from garbage);
* in binary every good record comes out when there is no garbage.

``--cases 1000000`` is the stress run (numpy random cases, seed given by ``--seed``); the
CI runs the same check through hypothesis (test/test_fastrak_stream.py), small and
derandomized.  Exit code 1 and the failing case's seed on a failure.
"""
import argparse
import sys
import time

import numpy as np

from .fastrak_device import encode_record, error_record, FastrakDevice
from .fastrak_stream import StreamParser

LAYOUTS = [((2, 4, 1), False), ((2, 4, 11, 1), False), ((52, 54, 61, 1), False),
           ((2, 4, 1), True), ((52, 54, 61, 1), True)]
ERRORS = (b' ', b'x', b'k')


def _status_record():
    dev = FastrakDevice(lambda t, h: None)
    dev.write(b'S', 0.0)
    return dev.read(1.0)


STATUS = _status_record()


def good_record(rng, items, binary):
    """One valid record with a random pose."""
    pos = rng.uniform(-0.9, 0.9, 3)
    rpy = rng.uniform([-3.1, -1.5, -3.1], [3.1, 1.5, 3.1])
    return encode_record(pos, rpy, items, binary, bool(rng.integers(2)), 1,
                         ERRORS[int(rng.integers(3))])


def random_case(rng):
    """Return (layout index, segments [(kind, bytes)], split points)."""
    li = int(rng.integers(len(LAYOUTS)))
    items, binary = LAYOUTS[li]
    segs = []
    for _ in range(int(rng.integers(1, 8))):
        k = int(rng.integers(5))
        if k <= 1:
            segs.append(('good', good_record(rng, items, binary)))
        elif k == 2:
            segs.append(('junk', rng.integers(0, 256, int(rng.integers(1, 60)),
                                              dtype=np.uint8).tobytes()))
        elif k == 3:
            r = good_record(rng, items, binary)
            segs.append(('junk', r[:int(rng.integers(1, len(r)))]))
        else:
            segs.append(('reply', STATUS if rng.integers(2) else error_record(b'Z', -99)))
    total = sum(len(b) for _k, b in segs)
    splits = sorted(rng.integers(0, total + 1, int(rng.integers(0, 6))).tolist())
    return li, segs, splits


def check_case(li, segs, splits):
    """Run one case; return '' if it passes, else the reason."""
    items, binary = LAYOUTS[li]
    stream = b''.join(b for _k, b in segs)
    whole = StreamParser(items, binary).feed(stream)
    parser = StreamParser(items, binary)
    pieces = []
    last = 0
    for s in list(splits) + [len(stream)]:
        pieces += parser.feed(stream[last:s])
        last = max(last, s)
        if len(parser.buf) > max(parser.length, 160):
            return f'buffer grew to {len(parser.buf)} bytes'
    if [r.raw for r in pieces] != [r.raw for r in whole]:
        return 'split feeding differs from whole feeding'
    goods = [b for k, b in segs if k == 'good']
    if not binary or all(k != 'junk' for k, _b in segs):
        raws = iter(r.raw for r in whole)
        for g in goods:
            if not any(g == r for r in raws):
                return f'good record lost: {g!r}'
    return ''


def main(argv=None):
    """Command line: run --cases random cases."""
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--cases', type=int, default=100000)
    ap.add_argument('--seed', type=int, default=0)
    a = ap.parse_args(argv)
    t0 = time.monotonic()
    for case in range(a.cases):
        rng = np.random.default_rng([a.seed, case])
        reason = check_case(*random_case(rng))
        if reason:
            print(f'case {case} (seed [{a.seed}, {case}]) FAILED: {reason}')
            return 1
        if case and case % 100000 == 0:
            print(f'{case} cases ok, {case / (time.monotonic() - t0):.0f} cases/s', flush=True)
    dt = time.monotonic() - t0
    print(f'{a.cases} cases ok in {dt:.1f} s ({a.cases / max(dt, 1e-9):.0f} cases/s)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
