# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""
The PC program of the testbed: estimator + control law + watchdog -> sticks.

One call of ``PcProgram.on_sample`` per tracker transaction (seed 000 section 6: the PC
reads the Polhemus over RS-232, differentiates, computes the law, writes the DAC).
The output is the normalized stick vector [roll, pitch, throttle, yaw] written to the
DAC (Joy order, ARCHITECTURE.md).  No clocks and no rclpy: the caller passes times.

``on_sample`` and ``on_tick`` run as numba row kernels (below; the pattern of
x4_rc_bridge/onboard.py): about 10 us per call for n = 1 instead of ~140 us of numpy
small-array overhead, linear in n for batch runs, and bit-identical to the numpy
functions of laws.py, calibration.py, estimator.py and pid.py they repeat.
"""

import math

from numba import njit
import numpy as np
from x4_common.spec import Spec, validate

from .calibration import DEFAULT_CALIBRATION, hover_volts_default, PcCalibration
from .estimator import FiniteDifference, TWO_PI
from .laws import AXIS_SIGN, COS_TILT_FLOOR, lqr_design, PAPER_LQR_K, PAPER_NS_BOUNDS
from .pid import CascadePid, TABLE2_GAINS, TABLE2_INTEG_LIM_XYZ, TABLE2_OUT_LIM_RPY

LAWS = ('nested_saturation', 'lqr', 'pid')

# Parameters of the PC program (flat, ROS-parameter friendly).
DEFAULT_PARAMS = {
    # attitude/position law: 'nested_saturation' (seed 000 eqs (32)-(33)), 'lqr'
    # (seed 000 eq (35), applied to both the roll and the pitch chains) or 'pid'
    # (seed 001 Table 2 cascade, pid.py; it also flies the throttle and yaw channels)
    'law': 'nested_saturation',
    'period_s': 0.017,                       # s, sample period T (seed 000 Table 1)
    'setpoint_m': [0.0, 0.0, 0.20],          # m, hover point (0, 0, 20) cm, seed 000 s7.2
    'yaw_setpoint_rad': 0.0,                 # rad, psi_d (seed 000 section 4)
    'ns_bounds_roll': list(PAPER_NS_BOUNDS),   # b_phi1..4, seed 000 Table 1
    'ns_bounds_pitch': list(PAPER_NS_BOUNDS),  # b_theta1..4, seed 000 Table 1
    # LQR gain: explicit 4 values, or empty -> the paper's printed K
    # (lqr_use_paper_gain True, seed 000 s4.1) or lqr_design(g) (False); the two
    # agree to the printed 4 decimals.
    'lqr_gain': [],
    'lqr_use_paper_gain': True,
    'a_z1': 0.001,     # V/(cm/s), seed 000 Table 1, rig scale (laws.altitude_volts)
    'a_z2': 0.002,     # V/cm, seed 000 Table 1
    'a_psi1': 2.374,   # V/(rad/s), seed 000 Table 1 (unit: see laws.yaw_volts)
    'a_psi2': 0.08,    # V/rad, seed 000 Table 1
    'hover_volts': hover_volts_default(),  # V, gravity trim, ~3.10 V (calibration.py)
    'watchdog_periods': 2.0,     # fault if no valid sample for this many periods
    'safe_descent_rate': 0.1,    # throttle stick / s ramp-down while in fault
    'g': 9.81,                   # m/s^2, seed 001 Table 1
    # law 'pid': the cascade PID of seed 001 Table 2, [Kp, Ki, Kd] per controller
    # (units and structure: x4_control/pid.py)
    'pid_x': list(TABLE2_GAINS['x']),
    'pid_y': list(TABLE2_GAINS['y']),
    'pid_z': list(TABLE2_GAINS['z']),
    'pid_roll': list(TABLE2_GAINS['roll']),
    'pid_pitch': list(TABLE2_GAINS['pitch']),
    'pid_yaw': list(TABLE2_GAINS['yaw']),
    'pid_integ_lim_xyz': list(TABLE2_INTEG_LIM_XYZ),  # seed 001 Table 2 integ_lim
    'pid_out_lim_rpy': list(TABLE2_OUT_LIM_RPY),      # seed 001 Table 2 out_lim
}
DEFAULT_PARAMS.update({k: (list(v) if isinstance(v, list) else v)
                       for k, v in DEFAULT_CALIBRATION.items()})

# The declaration of every PC parameter (type, range, unit, description, run-time
# changeability): the controller node declares these rows, make_params and the scenario
# check use them.  Run time: the law, set-points and gains (the node rebuilds the program
# with them); read-only: the sample period, g and the PC's model of the onboard
# electronics and DAC.  The rate_max/rate_gain/omega_max ranges are those of the onboard
# module they describe (x4_rc_bridge/onboard.py); rate_feedforward is a weight in [0, 1].
_PID_UNIT = '1/s^2, 1/s^3, 1/s'
_ROWS = {  # key: (unit, lo, hi, length, runtime, what)
    'law': ('-', None, None, None, True, 'control law'),
    'period_s': ('s', 0.001, 1.0, None, False, 'sample period T'),
    # seed 000's simulated figures fly to z_d = 20 m (x4_lab reproduces them): +-100 m
    'setpoint_m': ('m', -100.0, 100.0, 3, True, 'hover set-point x, y, z'),
    'yaw_setpoint_rad': ('rad', -3.1416, 3.1416, None, True, 'yaw set-point psi_d'),
    'ns_bounds_roll': ('rad/s^2', 0.0, 100.0, 4, True, 'nested saturation bounds b_phi1..4'),
    'ns_bounds_pitch': ('rad/s^2', 0.0, 100.0, 4, True,
                        'nested saturation bounds b_theta1..4'),
    'lqr_gain': ('SI per state', -1e4, 1e4, None, True,
                 'LQR gain K on [y, dy, phi, dphi], 4 values, or [0]: the default gain'),
    'lqr_use_paper_gain': ('-', None, None, None, True,
                           'default LQR gain: the printed K (true) or lqr_design(g)'),
    'a_z1': ('V/(cm/s)', 0.0, 10.0, None, True, 'altitude damping gain (rig scale)'),
    'a_z2': ('V/cm', 0.0, 10.0, None, True, 'altitude stiffness gain (rig scale)'),
    'a_psi1': ('V/(rad/s)', 0.0, 100.0, None, True, 'yaw damping gain'),
    'a_psi2': ('V/rad', 0.0, 100.0, None, True, 'yaw stiffness gain'),
    'hover_volts': ('V', 0.0, 5.0, None, True, 'throttle DAC gravity trim'),
    'watchdog_periods': ('-', 1.0, 100.0, None, True,
                         'fault after this many periods without a valid record'),
    'safe_descent_rate': ('1/s', 0.0, 10.0, None, True,
                          'throttle stick ramp-down rate in fault'),
    'g': ('m/s^2', 0.1, 100.0, None, False, 'gravity'),
    'pid_x': (_PID_UNIT, 0.0, 1e4, 3, True, 'law pid: Kp, Ki, Kd of x'),
    'pid_y': (_PID_UNIT, 0.0, 1e4, 3, True, 'law pid: Kp, Ki, Kd of y'),
    'pid_z': (_PID_UNIT, 0.0, 1e4, 3, True, 'law pid: Kp, Ki, Kd of z'),
    'pid_roll': (_PID_UNIT, 0.0, 1e4, 3, True, 'law pid: Kp, Ki, Kd of roll'),
    'pid_pitch': (_PID_UNIT, 0.0, 1e4, 3, True, 'law pid: Kp, Ki, Kd of pitch'),
    'pid_yaw': (_PID_UNIT, 0.0, 1e4, 3, True, 'law pid: Kp, Ki, Kd of yaw'),
    'pid_integ_lim_xyz': ('m s', 0.0, 1e4, 3, True, 'law pid: integral limits x, y, z'),
    'pid_out_lim_rpy': ('rad/s^2', 0.0, 1e4, 3, True, 'law pid: output limits roll, pitch, yaw'),
    'rate_max_rad_s': ('rad/s', 0.01, 50.0, 3, False,
                       'onboard full-stick rate roll, pitch, yaw (PC belief)'),
    'rate_gain_1_s': ('1/s', 0.01, 1000.0, 3, False,
                      'onboard rate loop gain roll, pitch, yaw (PC belief)'),
    'omega_max': ('rad/s', 1.0, 1e5, None, False, 'full-throttle rotor speed (PC belief)'),
    'dac_full_scale_volts': ('V', 0.1, 10.0, None, False, 'PCL-726 DAC full scale'),
    'rate_feedforward': ('-', 0.0, 1.0, None, True, 'rate estimate fed forward, weight'),
}


def _row_spec(key, default):
    # A key without a row gets a generic read-only one (no unit: test_params flags it).
    unit, lo, hi, length, runtime, what = _ROWS.get(
        key, (None, -1e6, 1e6, None, False, f'PC parameter {key}'))
    doc = f'{what} (x4_control/pc.py gives the source)'
    if isinstance(default, bool) or isinstance(default, str):
        return Spec(key, default, doc, choices=LAWS if key == 'law' else None, unit=unit,
                    runtime=runtime)
    if isinstance(default, (list, tuple)):   # ROS arrays cannot be empty: [0] = default
        default = [float(v) for v in default] or [0.0]
    else:
        default = float(default)
    return Spec(key, default, doc, lo, hi, length=length, unit=unit, runtime=runtime)


SPECS = [_row_spec(k, v) for k, v in DEFAULT_PARAMS.items()]

# Pose layout [x, y, z, roll, pitch, yaw]: the angles are differenced modulo 2 pi.
POSE_WRAP = (False, False, False, True, True, True)


def make_params(params=None):
    """
    Merge params over ``DEFAULT_PARAMS``, checked against SPECS (ValueError if bad).

    Unknown keys, values of the wrong type, out of range or non-finite, and unknown laws
    are refused naming the key, the value and what is allowed.  lqr_gain [0] (a ROS
    array cannot be empty) means [], the default gain.
    """
    p = {k: (list(v) if isinstance(v, list) else v) for k, v in DEFAULT_PARAMS.items()}
    if params:
        unknown = sorted(set(params) - set(DEFAULT_PARAMS))
        if unknown:
            raise ValueError(f'unknown PC parameters {unknown}; valid: {sorted(DEFAULT_PARAMS)}')
        p.update(validate(SPECS, params, fill=False))
    if p['lqr_gain'] == [0.0]:
        p['lqr_gain'] = []
    if len(p['lqr_gain']) not in (0, 4):
        raise ValueError(f"parameter 'lqr_gain': value {p['lqr_gain']!r} not allowed "
                         '(allowed: 4 values, or [0] for the default gain)')
    return p


def check_rules(p):
    """Build a program from the PC keys of a node parameter dict: ValueError if bad."""
    PcProgram({k: p[k] for k in DEFAULT_PARAMS if k in p}, n=1)


# --- numba row kernels ----------------------------------------------------------------
# Same pattern as x4_rc_bridge/onboard.py: the kernels loop over the vehicles with scalar
# math, so one on_sample costs a few microseconds for n = 1 and stays linear in n.  They
# repeat the numpy expressions of laws.py (nested_saturation, lqr_axis, altitude_volts,
# yaw_volts), calibration.py (PcCalibration), estimator.py (FiniteDifference) and pid.py
# (CascadePid) operation by operation, in the same order, so the results are
# bit-identical to those functions (test_pc.py checks it).  Only the yaw-error wrap
# angle(exp(1j x)) stays in numpy (PcProgram._wrapped_yaw_error): numpy's arctan2 may
# use a SIMD library whose last bit differs from libm's atan2.  The helpers take and
# return scalars only (an array argument costs a reference-count round trip per call),
# and all kernels live in this file because numba's cache only watches the file that
# defines the compiled function.

_JIT = {'cache': True, 'error_model': 'numpy'}
LAW_NS, LAW_LQR, LAW_PID = range(3)  # index in LAWS

# Float parameter vector of the kernels (built once by PcProgram._param_vector).
(V_PERIOD, V_TMO, V_TMO_EPS, V_DESCENT, V_G, V_SIGN_R, V_SIGN_P, V_AZ1, V_AZ2, V_HOVER,
 V_APSI1, V_APSI2, V_FF, V_FS, V_FLOOR) = range(15)
V_B_ROLL = 15     # b1..b4 of the roll chain
V_B_PITCH = 19    # b1..b4 of the pitch chain
V_K = 23          # LQR K0..K3
V_RATE_GAIN = 27  # calibration rate_gain roll, pitch, yaw [1/s]
V_RATE_MAX = 30   # calibration rate_max roll, pitch, yaw [rad/s]
V_PID = 33        # 6 x [kp, ki, kd, integ_lim, out_lim]: x, y, z, roll, pitch, yaw
NV = V_PID + 30


@njit(**_JIT)
def _clip(x, lo, hi):
    """Return np.clip(x, lo, hi) for scalars (maximum then minimum; NaN propagates)."""
    x = x if (x > lo or x != x) else lo
    return x if (x < hi or x != x) else hi


@njit(**_JIT)
def _maximum(a, b):
    """Return np.maximum(a, b) for scalars (NaN propagates)."""
    return a if (a >= b or a != a) else b


@njit(**_JIT)
def _wrap_pi(x):
    """Return np.mod(x + pi, 2 pi) - pi (estimator.FiniteDifference's angle wrap)."""
    y = x + math.pi
    if 0.0 < y < TWO_PI:   # fmod(y, 2 pi) is y exactly: skip the slow fmod
        return y - math.pi
    return y % TWO_PI - math.pi


@njit(**_JIT)
def _ns(p, v, a, w, b1, b2, b3, b4, sign, g):
    """Return laws.nested_saturation for scalars (seed 000 eq (32)/(33))."""
    sv = sign * v / g
    sp = sign * p / g
    inner4 = _clip(w + 3.0 * a + 3.0 * sv + sp, -b4, b4)
    inner3 = _clip(2.0 * a + w + sv + inner4, -b3, b3)
    inner2 = _clip(a + w + inner3, -b2, b2)
    return -_clip(w + inner2, -b1, b1)


@njit(**_JIT)
def _lqr(p, v, a, w, k0, k1, k2, k3, sign):
    """Return laws.lqr_axis for scalars (seed 000 eq (35))."""
    return -(k0 * sign * p + k1 * sign * v + k2 * a + k3 * w)


@njit(**_JIT)
def _altitude(z, zdot, zd, roll, pitch, a_z1, a_z2, hover_volts, floor):
    """Return laws.altitude_volts for scalars (seed 000 eqs (23)-(24), rig scale)."""
    r1 = -a_z1 * (zdot * 100.0) - a_z2 * (z * 100.0 - zd * 100.0)
    c = _maximum(math.cos(pitch) * math.cos(roll), floor)
    return (r1 + hover_volts) / c


@njit(**_JIT)
def _stick(tau, w, ff, rate_gain, rate_max):
    """Return PcCalibration.attitude_sticks for one axis."""
    return _clip((ff * w + tau / rate_gain) / rate_max, -1.0, 1.0)


@njit(**_JIT)
def _pid(e, integral, prev_e, has_prev, dt, kp, ki, kd, integ_lim, out_lim):
    """Return (u, new integral) of pid.Pid.update for one channel."""
    integral = _clip(integral + e * dt, -integ_lim, integ_lim)
    e_dot = (e - prev_e) / dt if has_prev else 0.0
    u = kp * e + ki * integral + kd * e_dot
    return _clip(u, -out_lim, out_lim), integral


@njit(**_JIT)
def _watchdog(t, has_valid, fault, t_last, fault_t0, fault_thr0, throttle, vec):
    """
    Return (fault, fault_t0, fault_thr0, throttle) of one vehicle after the watchdog.

    PcProgram's watchdog: enter fault when the last valid sample is older than the
    timeout; in fault the throttle ramps down (the caller zeroes the other sticks).
    """
    if has_valid and not fault and t - t_last > vec[V_TMO_EPS]:
        fault = True
        fault_t0 = t_last + vec[V_TMO]
        fault_thr0 = throttle
    if fault:
        ramp = fault_thr0 - vec[V_DESCENT] * _maximum(t - fault_t0, 0.0)
        throttle = _maximum(ramp, 0.0)
    return fault, fault_t0, fault_thr0, throttle


@njit(**_JIT)
def _sample_rows(t, pose, valid, werr, setpoint, vec, law, wrap, est_q, est_t, est_qdot,
                 est_has, pid_i, pid_e, pid_h, sticks, rejected, has_valid, t_last, fault,
                 fault_t0, fault_thr0, tau, volts_z, volts_psi, rates, used, age):
    """
    One tracker transaction for every vehicle; all state arrays advanced in place.

    Inputs t [s], pose (n, 6), valid (n,) bool, werr (n,) wrapped yaw error [rad],
    setpoint (3,) [m], vec (NV,), law (LAW_*), wrap (6,) bool; state: the estimator's
    (est_*), the cascade PID's packed (n, 6) arrays (pid_*) and PcProgram's own; outputs
    used (n,) bool and age (n,) [s].  Per vehicle: validity, restart, finite difference,
    law, watchdog, in the order of the numpy version.
    """
    g, fs, ff = vec[V_G], vec[V_FS], vec[V_FF]
    rg, rm = vec[V_RATE_GAIN:V_RATE_GAIN + 3], vec[V_RATE_MAX:V_RATE_MAX + 3]
    u = np.empty(6)
    for i in range(pose.shape[0]):
        finite = True
        for j in range(6):
            finite = finite and math.isfinite(pose[i, j])
        if valid[i] and not finite:
            rejected[i] += 1
        ok = valid[i] and finite
        used[i] = ok
        if ok:
            if fault[i] or (has_valid[i] and t - t_last[i] > vec[V_TMO_EPS]):
                # restart after a fault or an undetected gap: no derivative spike
                est_has[i] = False
                for j in range(6):
                    est_qdot[i, j] = 0.0
                    if law == LAW_PID:
                        pid_i[i, j] = 0.0
                        pid_e[i, j] = 0.0
                        pid_h[i, j] = False
                fault[i] = False
            # FiniteDifference.update
            dt = t - est_t[i]
            take = not est_has[i] or dt > 0.0
            for j in range(6):
                if not est_has[i]:
                    est_qdot[i, j] = 0.0
                elif dt > 0.0:
                    dq = pose[i, j] - est_q[i, j]
                    if wrap[j]:
                        dq = _wrap_pi(dq)
                    est_qdot[i, j] = dq / dt
                if take:
                    est_q[i, j] = pose[i, j]
            if take:
                est_t[i] = t
                est_has[i] = True
            # law
            phi, theta = pose[i, 3], pose[i, 4]
            if law == LAW_PID:
                for k in range(6):   # CascadePid.update: x, y, z, then roll, pitch, yaw
                    if k < 3:
                        e = setpoint[k] - pose[i, k]
                    elif k == 3:     # ENU/FLU: y'' = -g phi (seed 001 eq (28))
                        e = -u[1] / g - phi
                    elif k == 4:     # x'' = g theta
                        e = u[0] / g - theta
                    else:
                        e = werr[i]
                    b = V_PID + 5 * k
                    u[k], pid_i[i, k] = _pid(e, pid_i[i, k], pid_e[i, k], pid_h[i, k],
                                             vec[V_PERIOD], vec[b], vec[b + 1], vec[b + 2],
                                             vec[b + 3], vec[b + 4])
                    pid_e[i, k] = e
                    pid_h[i, k] = True
                t_r, t_p = u[3], u[4]
                c = _maximum(math.cos(phi) * math.cos(theta), vec[V_FLOOR])
                vz = vec[V_HOVER] * math.sqrt(_maximum((g + u[2]) / (g * c), 0.0))
                yaw = _stick(u[5], est_qdot[i, 5], ff, rg[2], rm[2])
                vpsi = yaw * fs
            else:
                ex = pose[i, 0] - setpoint[0]
                ey = pose[i, 1] - setpoint[1]
                if law == LAW_NS:
                    b = V_B_ROLL
                    t_r = _ns(ey, est_qdot[i, 1], phi, est_qdot[i, 3], vec[b], vec[b + 1],
                              vec[b + 2], vec[b + 3], vec[V_SIGN_R], g)
                    b = V_B_PITCH
                    t_p = _ns(ex, est_qdot[i, 0], theta, est_qdot[i, 4], vec[b], vec[b + 1],
                              vec[b + 2], vec[b + 3], vec[V_SIGN_P], g)
                else:
                    b = V_K
                    t_r = _lqr(ey, est_qdot[i, 1], phi, est_qdot[i, 3], vec[b], vec[b + 1],
                               vec[b + 2], vec[b + 3], vec[V_SIGN_R])
                    t_p = _lqr(ex, est_qdot[i, 0], theta, est_qdot[i, 4], vec[b],
                               vec[b + 1], vec[b + 2], vec[b + 3], vec[V_SIGN_P])
                vz = _altitude(pose[i, 2], est_qdot[i, 2], setpoint[2], phi, theta,
                               vec[V_AZ1], vec[V_AZ2], vec[V_HOVER], vec[V_FLOOR])
                vpsi = -vec[V_APSI1] * est_qdot[i, 5] - vec[V_APSI2] * werr[i]
                yaw = _clip(vpsi / fs, -1.0, 1.0)
            sticks[i, 0] = _stick(t_r, est_qdot[i, 3], ff, rg[0], rm[0])
            sticks[i, 1] = _stick(t_p, est_qdot[i, 4], ff, rg[1], rm[1])
            sticks[i, 2] = _clip(vz / fs, 0.0, 1.0)
            sticks[i, 3] = yaw
            tau[i, 0] = t_r
            tau[i, 1] = t_p
            volts_z[i] = vz
            volts_psi[i] = vpsi
            for j in range(6):
                rates[i, j] = est_qdot[i, j]
            t_last[i] = t
            has_valid[i] = True
        _safe_action_row(i, t, vec, sticks, has_valid, t_last, fault, fault_t0, fault_thr0,
                         age)


@njit(**_JIT)
def _safe_action_row(i, t, vec, sticks, has_valid, t_last, fault, fault_t0, fault_thr0, age):
    """Watchdog of row i at t [s] and, in fault, the safe action; return the fault flag."""
    fault[i], fault_t0[i], fault_thr0[i], thr = _watchdog(
        t, has_valid[i], fault[i], t_last[i], fault_t0[i], fault_thr0[i], sticks[i, 2], vec)
    if fault[i]:
        sticks[i, 0] = 0.0
        sticks[i, 1] = 0.0
        sticks[i, 2] = thr
        sticks[i, 3] = 0.0
    age[i] = t - t_last[i]
    return fault[i]


@njit(**_JIT)
def _tick_rows(t, vec, sticks, has_valid, t_last, fault, fault_t0, fault_thr0, age):
    """Watchdog of every vehicle at t [s]; age (n,) [s] out; returns whether any fault."""
    any_fault = False
    for i in range(sticks.shape[0]):
        if _safe_action_row(i, t, vec, sticks, has_valid, t_last, fault, fault_t0, fault_thr0,
                            age):
            any_fault = True
    return any_fault


class PcProgram:
    """
    The PC of the testbed for n vehicles.

    Per vehicle, on each tracker transaction (``on_sample``):

    * a sample is used only if ``valid`` and all six pose entries are finite;
      a valid-flagged sample with a non-finite entry is rejected and counted in
      ``status['rejected']`` (cumulative, (n,) int);
    * finite differences give [x', y', z', phi', theta', psi'] (Euler rates are used
      as body-rate estimates for the calibration: small angles);
    * roll chain (y - y_d, y', phi, phi') with ``AXIS_SIGN['roll']`` and pitch chain
      (x - x_d, x', theta, theta') with ``AXIS_SIGN['pitch']`` through the selected
      law -> angular accelerations -> roll/pitch sticks; altitude and yaw laws on the
      rig scale -> volts -> throttle and yaw sticks;
    * without a usable sample the DAC keeps its last value (zero-order hold).

    Watchdog (``on_tick`` for real time, also checked on every ``on_sample``): when the
    last valid sample is older than watchdog_periods * period_s the vehicle is in
    fault.  Safe action: roll, pitch and yaw sticks neutral (the onboard gyro loop then
    holds the body rates at zero, so the vehicle stays roughly level) and the throttle
    ramped down from the last commanded value at safe_descent_rate stick/s, starting at
    the instant the timeout expired, down to 0 (a slow landing; note that thrust goes
    as stick^2, so with the defaults the descent is gentle only for the first second).
    ``status['fault']`` is True.  Recovery: the next valid sample clears the fault and
    resets that vehicle's estimator, so the first derivative after the gap is zero,
    not a spike.  The same reset happens if a valid sample arrives after a gap longer
    than the timeout that no tick detected.  Before its first valid sample a vehicle
    outputs neutral sticks and zero throttle (``status['waiting']``).

    ``status`` keys: 'fault', 'waiting', 'used' (n,) bool; 'rejected' (n,) int;
    'age_s' (n,) s since the last valid sample (inf before the first); 'tau' (n, 2)
    [roll, pitch] rad/s^2; 'throttle_volts', 'yaw_volts' (n,) V; 'rates' (n, 6);
    'law' str.  With n = 1, ``if status['fault']:`` works directly.

    The parameters are packed for the kernels once, at construction (make a new
    program to change them); only the ``setpoint`` array (3,) is read on every call,
    so it may be changed in place (x4_lab.closed_loop does that for tracking).
    """

    def __init__(self, params=None, n=1):
        """Create the program; params overrides ``DEFAULT_PARAMS`` (ValueError if bad)."""
        self.p = make_params(params)
        self.n = int(n)
        p = self.p
        self.law = p['law']
        self.period_s = float(p['period_s'])
        self.timeout_s = float(p['watchdog_periods']) * self.period_s
        self.setpoint = np.asarray(p['setpoint_m'], dtype=float).reshape(3)
        self.bounds_roll = tuple(float(b) for b in p['ns_bounds_roll'])
        self.bounds_pitch = tuple(float(b) for b in p['ns_bounds_pitch'])
        if len(self.bounds_roll) != 4 or len(self.bounds_pitch) != 4:
            raise ValueError('ns_bounds_roll and ns_bounds_pitch need 4 values')
        self.g = float(p['g'])
        if p['lqr_gain'] is not None and len(p['lqr_gain']) > 0:
            self.lqr_gain = np.asarray(p['lqr_gain'], dtype=float).reshape(4)
        elif p['lqr_use_paper_gain']:
            self.lqr_gain = np.asarray(PAPER_LQR_K, dtype=float)
        else:
            self.lqr_gain = lqr_design(g=self.g)[0]
        self.cal = PcCalibration(p)
        self.est = FiniteDifference(self.n, 6, wrap_mask=POSE_WRAP)
        n = self.n
        self.pid = None
        if self.law == 'pid':
            gains = {a: tuple(float(v) for v in p['pid_' + a])
                     for a in ('x', 'y', 'z', 'roll', 'pitch', 'yaw')}
            self.pid = CascadePid(n, gains, p['pid_integ_lim_xyz'], p['pid_out_lim_rpy'])
        self._mask = np.ones(n, dtype=bool)
        self.sticks = np.zeros((n, 4))
        self.rejected = np.zeros(n, dtype=int)
        self.has_valid = np.zeros(n, dtype=bool)
        self.t_last = np.full(n, -np.inf)
        self.fault = np.zeros(n, dtype=bool)
        self.fault_t0 = np.zeros(n)
        self.fault_thr0 = np.zeros(n)
        self._last = {'tau': np.zeros((n, 2)), 'throttle_volts': np.zeros(n),
                      'yaw_volts': np.zeros(n), 'rates': np.zeros((n, 6))}
        # kernel inputs (parameters are read once, here; the set-point array is read on
        # every call, so it may be changed in place, as x4_lab.closed_loop does)
        self._law_code = LAWS.index(self.law)
        self._yaw_sp = float(p['yaw_setpoint_rad'])
        self._vec = self._param_vector()
        if self.pid is not None:
            self._pid_i, self._pid_e, self._pid_h = (self.pid.integral, self.pid.prev_e,
                                                     self.pid.has_prev)
        else:
            self._pid_i, self._pid_e = np.zeros((0, 6)), np.zeros((0, 6))
            self._pid_h = np.zeros((0, 6), dtype=bool)

    # --- kernel parameters and the yaw-error wrap --------------------------------------
    def _param_vector(self):
        """Return the float64 vector (NV,) of the parameters the kernels use."""
        p, cal = self.p, self.cal
        v = np.zeros(NV)
        v[:V_B_ROLL] = [self.period_s, self.timeout_s, self.timeout_s + 1e-9,
                        float(p['safe_descent_rate']), self.g, AXIS_SIGN['roll'],
                        AXIS_SIGN['pitch'], float(p['a_z1']), float(p['a_z2']),
                        float(p['hover_volts']), float(p['a_psi1']), float(p['a_psi2']),
                        cal.rate_feedforward, cal.dac_full_scale_volts, COS_TILT_FLOOR]
        v[V_B_ROLL:V_B_ROLL + 4] = self.bounds_roll
        v[V_B_PITCH:V_B_PITCH + 4] = self.bounds_pitch
        v[V_K:V_K + 4] = self.lqr_gain
        v[V_RATE_GAIN:V_RATE_GAIN + 3] = cal.rate_gain
        v[V_RATE_MAX:V_RATE_MAX + 3] = cal.rate_max
        if self.pid is not None:
            v[V_PID:] = [x for pid in self.pid.pos + self.pid.att
                         for x in (pid.kp, pid.ki, pid.kd, pid.integ_lim, pid.out_lim)]
        return v

    def _wrapped_yaw_error(self, pose):
        """
        Yaw error wrapped to [-pi, pi] (n,), as laws.yaw_volts / the PID law compute it.

        psi - psi_d for the seed 000 laws, psi_d - psi for the PID, through numpy's
        angle(exp(1j x)) (kept in numpy for bit-identical results, see the kernels).
        Rows with a non-finite yaw give NaN; they are rejected and the value is unused.
        """
        if self.law == 'pid':
            d = self._yaw_sp - pose[:, 5]
        else:
            d = pose[:, 5] - self._yaw_sp
        with np.errstate(invalid='ignore'):
            z = np.exp(1j * d)
        return np.arctan2(z.imag, z.real)

    def _status(self, age, used):
        last = self._last
        return {'tau': last['tau'].copy(), 'throttle_volts': last['throttle_volts'].copy(),
                'yaw_volts': last['yaw_volts'].copy(), 'rates': last['rates'].copy(),
                'fault': self.fault.copy(), 'waiting': ~self.has_valid, 'used': used,
                'rejected': self.rejected.copy(), 'age_s': age, 'law': self.law}

    # --- entry points --------------------------------------------------------------
    def on_sample(self, t_s, pose, valid):
        """
        Process one tracker transaction.

        Inputs:
            t_s: sampling instant of the record [s] (same clock as ``on_tick``).
            pose: (n, 6) [x, y, z, roll, pitch, yaw] (m, rad, ENU / ZYX Euler), or
                None for a transaction without a record.
            valid: (n,) bool (or scalar), the tracker's validity flag.

        Result:
            (sticks (n, 4) [roll, pitch, throttle, yaw], status dict).

        """
        t_s = float(t_s)
        n = self.n
        if pose is None:
            pose = np.zeros((n, 6))
            valid = np.zeros(n, dtype=bool)
        pose = np.ascontiguousarray(np.asarray(pose, dtype=float).reshape(n, 6))
        valid = np.asarray(valid, dtype=bool)
        if valid.shape != (n,):
            valid = np.broadcast_to(valid, (n,))
        valid = np.ascontiguousarray(valid)
        if self.pid is not None and not self.period_s > 0.0:
            raise ValueError('dt must be > 0')   # as Pid.update
        werr = self._wrapped_yaw_error(pose)
        used = np.empty(n, dtype=bool)
        age = np.empty(n)
        est, last = self.est, self._last
        setpoint = np.asarray(self.setpoint, dtype=float)
        _sample_rows(t_s, pose, valid, werr, setpoint, self._vec, self._law_code,
                     est.wrap_mask, est._q, est._t, est._qdot, est._has,
                     self._pid_i, self._pid_e, self._pid_h, self.sticks, self.rejected,
                     self.has_valid, self.t_last, self.fault, self.fault_t0,
                     self.fault_thr0, last['tau'], last['throttle_volts'],
                     last['yaw_volts'], last['rates'], used, age)
        self._mask = used
        return self.sticks.copy(), self._status(age, used)

    def on_tick(self, t_s):
        """
        Real-time watchdog check at time t_s [s].

        Result:
            (sticks (n, 4) or None, status): sticks only if some vehicle is in fault
            (they then need to be written to the DAC); None otherwise.

        """
        age = np.empty(self.n)
        any_fault = _tick_rows(float(t_s), self._vec, self.sticks, self.has_valid,
                               self.t_last, self.fault, self.fault_t0, self.fault_thr0, age)
        out = self.sticks.copy() if any_fault else None
        return out, self._status(age, np.zeros(self.n, dtype=bool))
