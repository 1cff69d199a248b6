# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""
Typed, range-checked, described ROS parameters from one declarative table.

Each node lists its parameters as ``Spec`` rows (x4_common.spec, pure Python; the pure
models and the scenario check use the same rows).  ``declare`` declares them with a
ParameterDescriptor (description with unit, type, range, read-only flag), checks every
value (YAML overrides included) and the node's cross-parameter rules, and returns a
plain dict for the pure model; a bad value stops the node before it does anything,
with a message naming the parameter, the value and the allowed range.

Run-time sets (the SetParameters service, i.e. ``ros2 param set``): ``declare`` puts
the Spec checks in front of rclpy's own descriptor checks, so a refused set carries
the same reason text as the scenario check (``Spec.check``: parameter, value, allowed
values), and a read-only parameter is refused as such.  The node's on-set callbacks
then see only acceptable values.
"""
from rcl_interfaces.msg import SetParametersResult

from x4_common.spec import Spec, table  # noqa: F401  (Spec re-exported for the nodes)


def _plain(value):
    return list(value) if isinstance(value, (list, tuple)) or hasattr(value, 'tolist') \
        and not isinstance(value, (str, bytes)) else value


def set_reason(spec, value) -> str:
    """Reason to refuse setting spec to value on a running node, '' if acceptable."""
    reason = spec.check(_plain(value))
    if reason:
        return reason
    if spec.fixed:
        return (f'parameter {spec.name!r} is read-only: it can only be set at start-up '
                '(--ros-args -p, a params file or the scenario)')
    return ''


def declare(node, specs, rules=None) -> dict:
    """
    Declare specs on node; return {name: value}; raise ValueError on a bad value.

    rules(values) -> None, optional: the cross-parameter checks of the node (raising
    ValueError); they run at start-up and on every run-time set, on the values the
    node would have after it.
    """
    out = {}
    for s in specs:
        value = node.declare_parameter(s.name, s.default, s.descriptor()).value
        reason = s.check(_plain(value))
        if reason:
            raise ValueError(reason)
        out[s.name] = _plain(value)
    if rules is not None:
        rules(dict(out))
    _guard_sets(node, specs, rules)
    return out


def _guard_sets(node, specs, rules):
    """Run the Spec checks (and rules) before rclpy's own, with their reason text."""
    tab = table(specs)
    rclpy_set = node.set_parameters_atomically    # what the parameter service calls

    def refuse(parameter_list):
        trial = None
        for p in parameter_list:
            s = tab.get(p.name)
            if s is None:
                continue                          # use_sim_time etc.: rclpy decides
            reason = set_reason(s, p.value)
            if not reason and rules is not None:
                if trial is None:
                    trial = {n: _plain(node.get_parameter(n).value) for n in tab}
                trial[p.name] = _plain(p.value)
                try:
                    rules(dict(trial))
                except ValueError as e:
                    reason = str(e)
            if reason:
                return SetParametersResult(successful=False, reason=reason)
        return None

    def guarded(parameter_list):
        return refuse(parameter_list) or rclpy_set(parameter_list)
    node.set_parameters_atomically = guarded
    # The same checks as an on-set callback, for in-process Node.set_parameters calls.
    node.add_on_set_parameters_callback(
        lambda params: refuse(params) or SetParametersResult(successful=True))


def on_set_checker(specs, extra=None):
    """Return an add_on_set_parameters_callback applying the Spec checks (+ extra)."""
    tab = table(specs)

    def check(params):
        for p in params:
            s = tab.get(p.name)
            reason = s.check(_plain(p.value)) if s is not None else ''
            if not reason and extra is not None:
                reason = extra(p)
            if reason:
                return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)
    return check
