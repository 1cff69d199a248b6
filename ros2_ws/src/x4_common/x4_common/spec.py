# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""
One declaration per parameter: type, range, unit, description, run-time changeability.

A ``Spec`` row is pure Python (no rclpy): the pure models validate their parameter
dicts with it (``validate``), the scenario check (x4_tools.scenario) refuses bad
scenario values with it, and ``x4_common.ros_params`` builds the ROS
ParameterDescriptor from it (``Spec.descriptor`` imports rcl_interfaces only when
called) and refuses bad ``SetParameters`` requests with the same reason text.

Run-time changes: a parameter is read-only (start-up only) unless its row says
``runtime=True``; the node that declares such a row applies a change in its
post-set callback.  ``read_only=True`` (the older field) still forces read-only.
"""
from dataclasses import dataclass
import math
import re

_TYPE_TEXT = {bool: 'true or false', int: 'an integer', float: 'a number', str: 'a string'}
_UNIT_IN_DOC = re.compile(r'\[([^\[\]]+)\]')


def _plain(value):
    """Convert numpy scalars/arrays, tuples and array.array to plain values and lists."""
    if hasattr(value, 'tolist') and not isinstance(value, (str, bytes)):
        return value.tolist()                      # numpy scalar / ndarray, array.array
    if isinstance(value, tuple):
        return list(value)
    return value


def _is_type(v, t):
    if t is bool:
        return isinstance(v, bool)
    if t is int:
        return isinstance(v, int) and not isinstance(v, bool)
    if t is float:
        return isinstance(v, float)
    return isinstance(v, t)


@dataclass(frozen=True)
class Spec:
    """
    One parameter: name, default (its type is the parameter's type), description.

    lo/hi bound numbers (and every element of a number array), inclusive; choices bound
    strings and integers (and every element of an array); length fixes an array's
    length.  unit is the physical unit ('s', 'm', 'rad/s', '-' for dimensionless); when
    it is None the last bracketed word of doc is taken ('period [s]' -> 's').
    runtime=True: may be changed on a running node (the node applies it); otherwise the
    parameter is read-only.
    """

    name: str
    default: object
    doc: str
    lo: float = None
    hi: float = None
    choices: tuple = None
    length: int = None
    read_only: bool = False
    unit: str = None
    runtime: bool = False

    # --- what is allowed ----------------------------------------------------------------
    @property
    def fixed(self) -> bool:
        """Return True if the parameter can only be set at start-up."""
        return self.read_only or not self.runtime

    @property
    def is_array(self) -> bool:
        """Return True for array parameters (default is a list)."""
        return isinstance(self.default, (list, tuple))

    @property
    def item_type(self):
        """Python type of the value (of each element, for arrays)."""
        if self.is_array:
            return type(self.default[0]) if len(self.default) else float
        return type(self.default)

    def unit_text(self) -> str:
        """Return the unit: the unit field, else the last [..] of doc, else ''."""
        if self.unit is not None:
            return self.unit
        found = _UNIT_IN_DOC.findall(self.doc)
        return found[-1] if found else ''

    def allowed(self) -> str:
        """Human-readable allowed values (type, range, choices, length, unit)."""
        t = _TYPE_TEXT.get(self.item_type, self.item_type.__name__)
        parts = [f'a list of {self.length or "any number of"} values, each {t}'
                 if self.is_array else t]
        if self.lo is not None or self.hi is not None:
            parts.append(f'in [{self.lo}, {self.hi}]')
        if self.choices:
            parts.append('one of ' + ', '.join(map(str, self.choices)))
        unit = self.unit_text()
        if unit and unit != '-' and self.item_type in (int, float):
            parts.append(unit)
        return ' '.join(parts)

    def description(self) -> str:
        """Descriptor text: doc, unit, allowed values, start-up only or run-time."""
        unit = self.unit_text()
        doc = self.doc if not unit or f'[{unit}]' in self.doc else f'{self.doc} [{unit}]'
        when = 'read-only: start-up only' if self.fixed else 'settable at run time'
        return f'{doc} (allowed: {self.allowed()}; {when})'

    # --- checking -----------------------------------------------------------------------
    def normalize(self, value):
        """Lossless conversion of a Python-side value (numpy, tuple, int for float)."""
        value = _plain(value)
        t = self.item_type
        if t is float:
            def f(v):
                return float(v) if isinstance(v, int) and not isinstance(v, bool) else v
            value = [f(v) for v in value] if isinstance(value, list) else f(value)
        return value

    def reason(self, value) -> str:
        """Return '' if value is acceptable (exact ROS type), else what is wrong."""
        value = _plain(value)
        if self.is_array != isinstance(value, list):
            return f'wrong type, {self.allowed()}'
        items = value if self.is_array else [value]
        if self.length is not None and len(items) != self.length:
            return f'{len(items)} values, {self.allowed()}'
        for v in items:
            if not _is_type(v, self.item_type):
                return f'wrong type, {self.allowed()}'
            if isinstance(v, float) and not math.isfinite(v):
                return f'not finite, {self.allowed()}'
            if self.lo is not None and v < self.lo or self.hi is not None and v > self.hi:
                return f'out of range, {self.allowed()}'
            if self.choices and v not in self.choices:
                return f'not one of {", ".join(map(str, self.choices))}'
        return ''

    def check(self, value) -> str:
        """Return '' if value is acceptable, else the reason naming name, value, range."""
        if not self.reason(value):
            return ''
        return (f'parameter {self.name!r}: value {_plain(value)!r} not allowed '
                f'(allowed: {self.allowed()})')

    # --- ROS ----------------------------------------------------------------------------
    def descriptor(self):
        """Build the ParameterDescriptor (rcl_interfaces imported only here)."""
        from rcl_interfaces.msg import (FloatingPointRange, IntegerRange,
                                        ParameterDescriptor, ParameterType)
        types = {bool: ParameterType.PARAMETER_BOOL, int: ParameterType.PARAMETER_INTEGER,
                 float: ParameterType.PARAMETER_DOUBLE, str: ParameterType.PARAMETER_STRING}
        arrays = {bool: ParameterType.PARAMETER_BOOL_ARRAY,
                  int: ParameterType.PARAMETER_INTEGER_ARRAY,
                  float: ParameterType.PARAMETER_DOUBLE_ARRAY,
                  str: ParameterType.PARAMETER_STRING_ARRAY}
        d = ParameterDescriptor(name=self.name, description=self.description(),
                                read_only=self.fixed,
                                type=(arrays if self.is_array else types)[self.item_type])
        extra = []
        if self.choices:
            extra.append('one of ' + ', '.join(map(str, self.choices)))
        if self.length is not None:
            extra.append(f'{self.length} values')
        if self.is_array and self.lo is not None:
            extra.append(f'each in [{self.lo}, {self.hi}]')
        d.additional_constraints = '; '.join(extra)
        if not self.is_array and self.lo is not None and self.hi is not None:
            if self.item_type is int:
                d.integer_range = [IntegerRange(from_value=int(self.lo), to_value=int(self.hi),
                                                step=0)]
            elif self.item_type is float:
                d.floating_point_range = [FloatingPointRange(
                    from_value=float(self.lo), to_value=float(self.hi), step=0.0)]
        return d


def table(specs) -> dict:
    """Return {name: Spec} of a list of specs."""
    return {s.name: s for s in specs}


def defaults(specs) -> dict:
    """Return {name: default} (lists copied) of a list of specs."""
    return {s.name: list(s.default) if s.is_array else s.default for s in specs}


def validate(specs, params, what='parameter', fill=True) -> dict:
    """
    Check a parameter dict against specs; return the normalized, complete copy.

    Unknown keys and bad values raise ValueError naming the key, the value and what is
    allowed (the text of ``Spec.check``).  fill: missing keys take their defaults.
    """
    tab = table(specs)
    params = dict(params or {})
    unknown = sorted(set(params) - set(tab))
    if unknown:
        raise ValueError(f'unknown {what}(s) {unknown}; valid: {sorted(tab)}')
    out = defaults(specs) if fill else {}
    for key, value in params.items():
        s = tab[key]
        value = s.normalize(value)
        reason = s.check(value)
        if reason:
            raise ValueError(reason)
        out[key] = value
    return out
