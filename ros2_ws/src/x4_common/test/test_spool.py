# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""Spool files: what is written is read back; a torn or corrupt tail loses only itself."""
import struct

import pytest

from x4_common.spool import read_spool, SpoolError, SpoolWriter


def _cdr(t_ns, payload=b''):
    return b'\x00\x01\x00\x00' + struct.pack('<iI', t_ns // 10**9, t_ns % 10**9) + payload


def _write(path, n=100, close=True):
    w = SpoolWriter(path)
    a = w.topic_id('/a', 'pkg/msg/A')
    b = w.topic_id('/b', 'pkg/msg/B')
    for i in range(n):
        w.write(a, '/a', _cdr(i * 1000, b'x' * (i % 7)))
        if i % 3 == 0:
            w.write(b, '/b', _cdr(i * 1000 + 1))
        w.count_received('/in')
        if i == n // 2:
            w.flush()
    if close:
        w.close()
    else:
        w.f.flush()
    return w


def test_round_trip_and_trailer_counts(tmp_path):
    p = tmp_path / 'n.x4spool'
    _write(p)
    sp = read_spool(p)
    assert sp['complete'] and sp['bytes_dropped'] == 0
    assert sp['topics'] == {0: ('/a', 'pkg/msg/A'), 1: ('/b', 'pkg/msg/B')}
    assert sp['counts']['published'] == {'/a': 100, '/b': 34}
    assert sp['counts']['received'] == {'/in': 100}
    a = [m for m in sp['messages'] if m[0] == 0]
    assert [t for _, t, _, _ in a] == [i * 1000 for i in range(100)]
    _, t, off, n = a[5]
    assert sp['data'][off:off + n] == _cdr(5000, b'x' * 5)


def test_never_overwrites_an_existing_file(tmp_path):
    p = tmp_path / 'n.x4spool'
    p.write_text('mine')
    with pytest.raises(FileExistsError):
        SpoolWriter(p)
    assert p.read_text() == 'mine'


@pytest.mark.parametrize('cut', [1, 5, 13, 40, 97])
def test_torn_tail_keeps_every_complete_record(tmp_path, cut):
    p = tmp_path / 'n.x4spool'
    _write(p, close=False)
    full = read_spool(p)
    data = p.read_bytes()
    p.write_bytes(data[:-cut])
    torn = read_spool(p)
    assert not torn['complete']
    assert torn['messages'] == full['messages'][:len(torn['messages'])]
    complete = [m for m in full['messages'] if m[2] + m[3] <= len(data) - cut]
    assert torn['messages'] == complete


def test_flipped_byte_stops_at_the_corrupt_record(tmp_path):
    p = tmp_path / 'n.x4spool'
    _write(p)
    data = bytearray(p.read_bytes())
    data[len(data) // 2] ^= 0xFF
    p.write_bytes(bytes(data))
    sp = read_spool(p)
    assert not sp['complete'] and sp['bytes_dropped'] > 0
    assert 0 < len(sp['messages']) < 134


def test_not_a_spool_is_refused(tmp_path):
    p = tmp_path / 'x'
    p.write_bytes(b'hello world')
    with pytest.raises(SpoolError, match='not an x4 spool'):
        read_spool(p)
