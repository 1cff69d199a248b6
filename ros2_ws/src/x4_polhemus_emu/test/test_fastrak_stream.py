# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""The stream parser: resynchronization on garbage, split reads, truncated records."""
from hypothesis import given, HealthCheck, settings, strategies as st
import numpy as np
from x4_polhemus_emu.fastrak_device import encode_record
from x4_polhemus_emu.fastrak_fuzz import check_case, good_record, LAYOUTS, random_case, \
    STATUS
from x4_polhemus_emu.fastrak_stream import record_to_pose, StreamParser

SMALL = settings(max_examples=150, derandomize=True, deadline=None, database=None,
                 suppress_health_check=[HealthCheck.too_slow])


@st.composite
def cases(draw):
    li = draw(st.integers(0, len(LAYOUTS) - 1))
    items, binary = LAYOUTS[li]
    segs = []
    for kind in draw(st.lists(st.sampled_from(['good', 'junk', 'cut', 'reply']),
                              min_size=1, max_size=6)):
        if kind == 'good':
            rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
            segs.append(('good', good_record(rng, items, binary)))
        elif kind == 'junk':
            segs.append(('junk', draw(st.binary(min_size=1, max_size=60))))
        elif kind == 'cut':
            rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
            r = good_record(rng, items, binary)
            segs.append(('junk', r[:draw(st.integers(1, len(r) - 1))]))
        else:
            segs.append(('reply', STATUS))
    total = sum(len(b) for _k, b in segs)
    splits = sorted(draw(st.lists(st.integers(0, total), max_size=5)))
    return li, segs, splits


@SMALL
@given(cases())
def test_parser_resynchronizes_and_ignores_how_reads_are_split(case):
    assert check_case(*case) == ''


@SMALL
@given(st.binary(max_size=400), st.lists(st.integers(0, 400), max_size=8))
def test_parser_survives_any_bytes(data, splits):
    for items, binary in LAYOUTS:
        p = StreamParser(items, binary)
        last = 0
        for s in sorted(splits) + [len(data)]:
            p.feed(data[last:s])
            last = max(last, s)
            assert len(p.buf) <= max(p.length, 160)


def test_numpy_cases_as_the_stress_command_runs_them():
    for case in range(300):
        assert check_case(*random_case(np.random.default_rng([0, case]))) == ''


def test_a_record_split_byte_by_byte_and_garbage_in_between():
    rec = encode_record([0.1, 0.2, 0.3], [0.01, 0.02, 0.03])
    p = StreamParser()
    out = []
    for b in b'\x00junk01 ' + rec[:20] + rec + b'2 E' + rec:
        out += p.feed(bytes([b]))
    assert [r.raw for r in out] == [rec, rec]
    pos, rpy = record_to_pose(out[0], p.metres_per_unit)
    np.testing.assert_allclose(pos, [0.1, 0.2, 0.3], atol=0.0026 * 0.1)
    np.testing.assert_allclose(rpy, [0.01, 0.02, 0.03], atol=1e-4)
