# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""Scenario files: load, validate against the nodes' own parameter tables, map to params.

A scenario is a YAML mapping (see scenarios/*.yaml and README):

    name: hover_ns                 # run / bag name
    duration_s: 140.0              # simulated seconds
    seed: 1                        # tracker noise seed
    mode: lockstep                 # lockstep | realtime
    initial: {position_m: [x, y, z], rpy_deg: [roll, pitch, yaw]}
    channels: {roll: auto, pitch: auto, throttle: auto, yaw: auto}
    pilot_sticks: [roll, pitch, throttle, yaw]
    disturbances: [{t_s: 25, axis: y, delta_m: -0.20, hold_s: 1.0}, ...]
    controller: {law: nested_saturation, ...}   # x4_control parameters
    tracker: {model: fastrak, ...}              # x4_polhemus_emu parameters
    plant: {...}                                # x4_sim parameters
    radio: {...}                                # x4_rc_bridge parameters
    serial_link: auto              # '' (default) | auto | a path: the PC reads the
                                   # Fastrak through a pty (real time only; README)

Every value is checked with the same Spec table the receiving node declares (one
source of truth for types and ranges) and with the pure models' validators, before any
process starts; an error names the field, the value and what is allowed.
"""
import math
from pathlib import Path
import sys

import yaml

from x4_control.controller_node import SPECS as CONTROL_SPECS
from x4_polhemus_emu.polhemus_node import SPECS as TRACKER_SPECS
from x4_rc_bridge.radio_model import channel_index, CHANNELS, parse_mode
from x4_rc_bridge.rc_bridge_node import SPECS as RADIO_SPECS
from x4_sim.disturbances import parse_schedule
from x4_sim.sim_node import SPECS as SIM_SPECS

TOP_KEYS = {'name', 'description', 'duration_s', 'seed', 'mode', 'initial', 'channels',
            'pilot_sticks', 'disturbances', 'controller', 'tracker', 'plant', 'radio',
            'serial_link'}
MODES = ('lockstep', 'realtime')
NODES = ('sim', 'polhemus', 'controller', 'rc_bridge')
# Parameters the launcher owns (set from top-level fields), not settable in sections.
OWNED = {'lockstep', 'lockstep_wait_topics', 'initial_position_m', 'initial_rpy_rad',
         'disturbances_yaml', 'end_time_s', 'seed', 'pilot_sticks'} | {
             f'mode_{c}' for c in CHANNELS} | {'serial_link', 'input', 'serial_port'}


class ScenarioError(ValueError):
    """A malformed scenario: the message names the field, the value and the rule."""


def _show(value, limit=200):
    """repr(value) for a message, cut to limit characters; never raises."""
    try:
        text = repr(value)
    except (ValueError, RecursionError):   # an integer of > 4300 digits, deep nesting
        text = (f'<integer of {value.bit_length()} bits>' if isinstance(value, int)
                else f'<{type(value).__name__}>')
    return text if len(text) <= limit else text[:limit] + '...'


def _name(key):
    """A mapping key as text for a message (keys need not be strings in YAML)."""
    return key if isinstance(key, str) else _show(key)


def _err(field, value, allowed):
    raise ScenarioError(f'scenario field {field!r}: value {_show(value)} not allowed '
                        f'(allowed: {allowed})')


def _number(field, value, lo, hi):
    # lo <= value <= hi first: exact for any int (math.isfinite overflows on huge ones)
    if isinstance(value, bool) or not isinstance(value, (int, float)) \
            or not lo <= value <= hi:
        _err(field, value, f'a number in [{lo}, {hi}]')
    return float(value)


def _float_of_int(v):
    """An int (not a bool) that fits in a float as a float; anything else unchanged."""
    if isinstance(v, int) and not isinstance(v, bool) and abs(v) <= sys.float_info.max:
        return float(v)
    return v


def _vector(field, value, n, lo, hi):
    if not isinstance(value, (list, tuple)) or len(value) != n:
        _err(field, value, f'a list of {n} numbers in [{lo}, {hi}]')
    return [_number(f'{field}[{i}]', v, lo, hi) for i, v in enumerate(value)]


def _section(field, given, specs):
    """Check a parameter section against a node's Spec table; return {name: value}."""
    if given is None:
        return {}
    if not isinstance(given, dict):
        _err(field, given, 'a mapping of parameter names to values')
    table = {s.name: s for s in specs}
    out = {}
    for key, value in given.items():
        if key not in table or key in OWNED:
            valid = ', '.join(sorted(k for k in table if k not in OWNED))
            raise ScenarioError(f'scenario field {field}.{_name(key)}: unknown parameter '
                                f'(valid: {valid})')
        spec = table[key]
        if isinstance(spec.default, float):
            value = _float_of_int(value)
        if isinstance(spec.default, list) and isinstance(value, list):
            value = [_float_of_int(v) if isinstance(spec.default[0], float) else v
                     for v in value]
        if type(value) is not type(spec.default) and not (
                isinstance(spec.default, list) and isinstance(value, list)):
            _err(f'{field}.{key}', value, f'a {type(spec.default).__name__}; '
                 f'{spec.allowed()}')
        try:
            reason = spec.check(value)
        except (ValueError, RecursionError):   # its message repr()s a > 4300-digit integer
            reason = 'not printable'
        if reason:
            _err(f'{field}.{key}', value, spec.allowed())
        out[key] = value
    return out


def load(path):
    """Read and validate a scenario file; return the validated scenario dict."""
    path = Path(path)
    try:
        raw = yaml.safe_load(path.read_text(encoding='utf-8'))
    except OSError as e:
        raise ScenarioError(f'cannot read scenario {path}: {e.strerror}') from None
    except UnicodeDecodeError as e:
        raise ScenarioError(f'scenario {path} is not UTF-8 text: {e}') from None
    except (yaml.YAMLError, ValueError) as e:   # ValueError: an integer of > 4300 digits
        raise ScenarioError(f'scenario {path} is not valid YAML: {e}') from None
    except RecursionError:
        raise ScenarioError(f'scenario {path} is not valid YAML: nested too deeply') from None
    return validate(raw, default_name=path.stem)


def validate(raw, default_name='scenario'):
    """Validate a scenario mapping (see the module docstring)."""
    if not isinstance(raw, dict):
        _err('<top>', raw, 'a YAML mapping')
    unknown = sorted(set(raw) - TOP_KEYS, key=lambda k: (not isinstance(k, str), _show(k)))
    if unknown:
        raise ScenarioError(f'scenario field {_show(unknown[0])}: unknown (valid: '
                            f"{', '.join(sorted(TOP_KEYS))})")
    sc = {'name': _name(raw.get('name', default_name)),
          'description': _name(raw.get('description', ''))}
    if not sc['name'].replace('_', '').replace('-', '').isalnum():
        _err('name', sc['name'], 'letters, digits, _ and -')
    sc['duration_s'] = _number('duration_s', raw.get('duration_s', 10.0), 0.01, 1e5)
    seed = raw.get('seed', 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**31:
        _err('seed', seed, 'an integer in [0, 2147483647]')
    sc['seed'] = seed
    sc['mode'] = raw.get('mode', 'lockstep')
    if sc['mode'] not in MODES:
        _err('mode', sc['mode'], ' | '.join(MODES))
    initial = raw.get('initial') or {}
    if not isinstance(initial, dict) or set(initial) - {'position_m', 'rpy_deg'}:
        _err('initial', initial, 'a mapping with position_m and/or rpy_deg')
    sc['position_m'] = _vector('initial.position_m', initial.get('position_m', [0, 0, 0]),
                               3, -10.0, 10.0)
    sc['rpy_deg'] = _vector('initial.rpy_deg', initial.get('rpy_deg', [0, 0, 0]),
                            3, -180.0, 180.0)
    channels = raw.get('channels') or {}
    if not isinstance(channels, dict):
        _err('channels', channels, 'a mapping channel -> auto | manual')
    sc['modes'] = {c: 'manual' for c in CHANNELS}
    for name, mode in channels.items():
        try:
            ch = CHANNELS[channel_index(_name(name))]
            sc['modes'][ch] = 'auto' if parse_mode(_name(mode)) else 'manual'
        except ValueError as e:
            raise ScenarioError(f'scenario field channels.{_name(name)}: {e}') from None
    sc['pilot_sticks'] = _vector('pilot_sticks', raw.get('pilot_sticks', [0, 0, 0, 0]),
                                 4, -1.0, 1.0)
    dist = raw.get('disturbances') or []
    try:
        parse_schedule(dist)
    except ValueError as e:
        raise ScenarioError(f'scenario field disturbances: {e}') from None
    sc['disturbances'] = dist
    sc['serial_link'] = _serial_link(raw.get('serial_link', ''), sc['mode'])
    sc['sections'] = {
        'controller': _section('controller', raw.get('controller'), CONTROL_SPECS),
        'tracker': _section('tracker', raw.get('tracker'), TRACKER_SPECS),
        'plant': _section('plant', raw.get('plant'), SIM_SPECS),
        'radio': _section('radio', raw.get('radio'), RADIO_SPECS),
    }
    _check_models(sc)
    return sc


def _check_models(sc):
    """Run the pure models' own validators on the merged parameters."""
    from x4_control.controller_node import _pc_params
    from x4_control.pc import DEFAULT_PARAMS as PC_DEFAULTS, PcProgram
    from x4_polhemus_emu.fastrak_model import DEFAULT_PARAMS as FT_DEFAULTS, validate_params
    pc = dict(PC_DEFAULTS, **sc['sections']['controller'])
    ft = {k: v for k, v in sc['sections']['tracker'].items() if k in FT_DEFAULTS}
    for field, check in (('controller', lambda: PcProgram(_pc_params(pc))),
                         ('tracker', lambda: validate_params(ft))):
        try:
            check()
        except ValueError as e:
            raise ScenarioError(f'scenario field {field}: {e}') from None


def _serial_link(value, mode):
    if value in ('', None, False):
        return ''
    if not isinstance(value, str):
        _err('serial_link', value, "'' | auto | a path")
    if mode != 'realtime':
        _err('serial_link', value, 'only with mode: realtime (the bytes move on the wall '
             'clock; lockstep is not kept across the pty)')
    return value


def node_params(sc, lockstep_wait_topics, out_dir=None):
    """Per-node ROS parameter dicts for a validated scenario."""
    lock = sc['mode'] == 'lockstep'
    sim = dict(sc['sections']['plant'], lockstep=lock, end_time_s=sc['duration_s'],
               initial_position_m=sc['position_m'],
               initial_rpy_rad=[math.radians(a) for a in sc['rpy_deg']],
               disturbances_yaml=yaml.safe_dump(sc['disturbances'], default_flow_style=True),
               lockstep_wait_topics=lockstep_wait_topics)
    if lock:   # nodes use stamps in lockstep; /clock only serves logs and progress
        sim.setdefault('clock_period_s', 0.1)
    tracker = dict(sc['sections']['tracker'], lockstep=lock, seed=sc['seed'])
    control = dict(sc['sections']['controller'], lockstep=lock)
    radio = dict(sc['sections']['radio'], lockstep=lock, pilot_sticks=sc['pilot_sticks'],
                 **{f'mode_{c}': m for c, m in sc['modes'].items()})
    if sc.get('serial_link'):
        _serial_params(sc['serial_link'], out_dir, tracker, control)
    for d in (tracker, control, radio):
        d['use_sim_time'] = True
    return {'sim': sim, 'polhemus': tracker, 'controller': control, 'rc_bridge': radio}


def _serial_params(link, out_dir, tracker, control):
    """The tracker opens the pty at link ('auto': <out>/fastrak.tty), the PC reads it."""
    from x4_polhemus_emu.fastrak_model import DEFAULT_PARAMS as FT
    path = str(Path(out_dir or '.') / 'fastrak.tty') if link == 'auto' else str(link)
    tracker['serial_link'] = path
    control.update(input='serial', serial_port=path,
                   serial_baud=int(tracker.get('serial_baud') or tracker.get('baud', FT['baud'])),
                   serial_source_position_m=[float(v) for v in tracker.get(
                       'source_position_m', FT['source_position_m'])],
                   serial_hemisphere=[float(v) for v in tracker.get('hemisphere',
                                                                    FT['hemisphere'])])
