# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""Tests of the Draganflyer onboard model: mixer, hover, rate loop signs, hold."""

import numpy as np
import pytest
from x4_rc_bridge import onboard as ob

P = ob.validate_params()


def test_allocation_matrix_conventions():
    a = ob.allocation_matrix(P)
    k, lk, b = P['k_thrust'], P['arm_m'] * P['k_thrust'], P['b_drag']
    w2 = np.array([1.0, 2.0, 3.0, 4.0])
    t, tx, ty, tz = a @ w2
    assert t == pytest.approx(k * 10.0)
    assert tx == pytest.approx(lk * (2.0 - 4.0))
    assert ty == pytest.approx(lk * (3.0 - 1.0))
    assert tz == pytest.approx(b * (2.0 + 4.0 - 1.0 - 3.0))


def test_mix_unmix_round_trip():
    rng = np.random.default_rng(3)
    n = 200
    w_true = rng.uniform(300.0, 900.0, size=(n, 4))
    thrust, torque = ob.unmix(w_true, P)
    w = ob.mix(thrust, torque, P)
    np.testing.assert_allclose(w, w_true, rtol=1e-9)
    t2, tau2 = ob.unmix(w, P)
    np.testing.assert_allclose(t2, thrust, rtol=1e-9)
    np.testing.assert_allclose(tau2, torque, rtol=1e-9, atol=1e-12)


def test_mix_saturation_limits_and_priority():
    wmax = P['omega_max']
    # zero thrust: motors stay stopped whatever torque is asked
    np.testing.assert_array_equal(ob.mix([0.0], [[0.1, -0.1, 0.05]], P), np.zeros((1, 4)))
    # near full throttle: roll torque kept by lowering thrust, yaw sacrificed
    thrust = 4 * P['k_thrust'] * (0.95 * wmax) ** 2
    want = np.array([[0.3, 0.0, 0.1]])
    w = ob.mix([thrust], want, P)
    assert np.all(w >= 0) and np.all(w <= wmax + 1e-9)
    t_got, tau_got = ob.unmix(w, P)
    assert tau_got[0, 0] == pytest.approx(0.3)
    assert t_got[0] < thrust
    assert 0.0 <= tau_got[0, 2] < 0.1
    # enormous commands stay inside [0, omega_max]
    w = ob.mix([1e3, -1.0], [[50.0, -50.0, 50.0], [1.0, 1.0, 1.0]], P)
    assert np.all(np.isfinite(w)) and np.all(w >= 0) and np.all(w <= wmax + 1e-9)


def test_hover_equal_speeds():
    s_hover = ob.hover_throttle(P)
    w_hover = np.sqrt(P['mass_kg'] * 9.81 / (4 * P['k_thrust']))
    assert s_hover == pytest.approx(w_hover / P['omega_max'])
    board = ob.Onboard(P, n=3)
    w = board.update(np.tile([0.0, 0.0, s_hover, 0.0], (3, 1)), np.zeros((3, 3)))
    np.testing.assert_allclose(w, w_hover, rtol=1e-12)
    thrust, _ = ob.unmix(w, P)
    np.testing.assert_allclose(thrust, P['mass_kg'] * 9.81, rtol=1e-12)
    # commanded rate equal to measured rate: zero torque, still hover
    rate = np.tile(np.array(P['rate_max_rad_s']) * [0.5, -0.2, 0.1], (3, 1))
    w = board.update(np.tile([0.5, -0.2, s_hover, 0.1], (3, 1)), rate)
    np.testing.assert_allclose(w, w_hover, rtol=1e-12)


def test_roll_stick_speeds_up_left_rotor():
    board = ob.Onboard(P)
    s = ob.hover_throttle(P)
    w = board.update([[0.3, 0.0, s, 0.0]], [[0.0, 0.0, 0.0]])[0]
    assert w[1] > w[3]
    assert w[0] == pytest.approx(w[2])
    _, tau = ob.unmix(w[None], P)
    assert tau[0, 0] == pytest.approx(
        P['ixx'] * P['rate_gain_1_s'][0] * P['rate_max_rad_s'][0] * 0.3)
    w = board.update([[0.0, 0.3, s, 0.0]], [[0.0, 0.0, 0.0]])[0]
    assert w[2] > w[0]  # positive pitch: rear rotor faster
    w = board.update([[0.0, 0.0, s, 0.3]], [[0.0, 0.0, 0.0]])[0]
    assert w[1] + w[3] > w[0] + w[2]  # positive yaw: clockwise rotors faster


def test_rate_loop_damps():
    board = ob.Onboard(P, n=1)
    s = ob.hover_throttle(P)
    for axis in range(3):
        gyro = np.zeros((1, 3))
        gyro[0, axis] = 0.5
        board.update([[0.0, 0.0, s, 0.0]], gyro)
        assert board.torque[0, axis] < 0.0
        assert board.torque[0, axis] == pytest.approx(
            -[P['ixx'], P['iyy'], P['izz']][axis] * P['rate_gain_1_s'][axis] * 0.5)
        others = [i for i in range(3) if i != axis]
        np.testing.assert_array_equal(board.torque[0, others], 0.0)


def test_nan_input_holds_last_good():
    board = ob.Onboard(P, n=2)
    s = ob.hover_throttle(P)
    sticks = np.array([[0.2, 0.0, s, 0.0], [0.0, -0.1, s, 0.0]])
    gyro = np.array([[0.1, 0.0, 0.0], [0.0, 0.2, 0.0]])
    good = board.update(sticks, gyro)
    bad_sticks = sticks.copy()
    bad_sticks[0, 0] = np.nan
    bad_gyro = gyro.copy()
    bad_gyro[1, 1] = np.inf
    bad_gyro[1, 2] = np.nan
    held = board.update(bad_sticks, bad_gyro)
    np.testing.assert_array_equal(held, good)
    np.testing.assert_array_equal(board.rejected, [1, 2])


def test_validate_params():
    assert ob.validate_params({'omega_max': 800})['omega_max'] == 800.0
    with pytest.raises(ValueError,
                       match=r"'mass_kg': value -1.0 not allowed.*\[0.001, 100.0\] kg"):
        ob.validate_params({'mass_kg': -1.0})
    with pytest.raises(ValueError, match='rate_gain_1_s'):
        ob.validate_params({'rate_gain_1_s': [10.0, 10.0]})
    with pytest.raises(ValueError, match='k_thrust'):
        ob.validate_params({'k_thrust': float('nan')})
    with pytest.raises(ValueError, match='unknown onboard parameter'):
        ob.validate_params({'mass': 0.5})


def _lexicographic_lp(thrust, torque):
    """Solve the allocation by three linear programs (scipy) on x = [s, m, e]."""
    from scipy.optimize import linprog
    k, lk, b = P['k_thrust'], P['arm_m'] * P['k_thrust'], P['b_drag']
    w2max = P['omega_max'] ** 2
    m_cmd = min(max(thrust / (4 * k), 0.0), w2max)
    r, p, q = torque[0] / (2 * lk), torque[1] / (2 * lk), torque[2] / (4 * b)
    # w^2 = m [1 1 1 1] + s [-p r p -r] + e sign(q) [-1 1 -1 1], 0 <= e <= |q|
    g = np.sign(q) * np.array([-1.0, 1.0, -1.0, 1.0])
    rows = np.column_stack([[-p, r, p, -r], np.ones(4), g])
    a_ub = np.vstack([rows, -rows])
    b_ub = np.concatenate([np.full(4, w2max), np.zeros(4)])
    bounds = [(0, 1), (0, m_cmd), (0, abs(q))]
    x = None
    for obj in range(3):
        c = np.zeros(3)
        c[obj] = -1.0
        res = linprog(c, A_ub=a_ub, b_ub=b_ub, bounds=bounds, method='highs')
        assert res.status == 0
        x = res.x
        bounds[obj] = (x[obj] - 1e-9 * (1 + abs(x[obj])), x[obj])
    return x


def test_mix_priority_matches_reference_lp():
    rng = np.random.default_rng(4)
    wmax = P['omega_max']
    for _ in range(200):
        thrust = 4 * P['k_thrust'] * (rng.uniform(0.0, 1.05) * wmax) ** 2
        torque = rng.normal(0.0, [0.4, 0.4, 0.15])
        w = ob.mix([thrust], [torque], P)[0]
        assert np.all(w >= 0) and np.all(w <= wmax * (1 + 1e-12))
        t_got, tau_got = ob.unmix(w[None], P)
        s_ref, m_ref, e_ref = _lexicographic_lp(thrust, torque)
        s_got = tau_got[0, 0] / torque[0]
        assert s_got == pytest.approx(s_ref, abs=1e-6)
        assert tau_got[0, 1] == pytest.approx(s_ref * torque[1], abs=1e-6)
        assert t_got[0] == pytest.approx(4 * P['k_thrust'] * m_ref, rel=1e-6, abs=1e-9)
        e_got = tau_got[0, 2] / (4 * P['b_drag']) * np.sign(torque[2])
        assert e_got == pytest.approx(e_ref, rel=1e-6, abs=1e-2)  # w^2 units


def test_mix_is_continuous_across_yaw_sign():
    thrust = 4 * P['k_thrust'] * (0.97 * P['omega_max']) ** 2
    ws = [ob.mix([thrust], [[0.2, -0.1, tz]], P)[0] for tz in (-1e-9, 0.0, 1e-9)]
    np.testing.assert_allclose(ws[0], ws[1], atol=1e-3)
    np.testing.assert_allclose(ws[2], ws[1], atol=1e-3)


def _reference_mix(thrust, torque, params):
    """Vectorized numpy form of the priority mixer (the pre-numba code), for comparison."""
    k, lk, b = params['k_thrust'], params['arm_m'] * params['k_thrust'], params['b_drag']
    w2max = params['omega_max'] ** 2

    def ratio(num, den):
        out = np.full(np.broadcast(num, den).shape, np.inf)
        return np.divide(num, den, out=out, where=den > 0)

    m_cmd = thrust / (4.0 * k)
    m = np.clip(m_cmd, 0.0, w2max)
    r, p, q = torque[:, 0] / (2.0 * lk), torque[:, 1] / (2.0 * lk), torque[:, 2] / (4.0 * b)
    up13 = q < 0.0
    hd = np.where(up13, np.abs(r), np.abs(p))
    hu = np.where(up13, np.abs(p), np.abs(r))
    yq = np.abs(q)
    s = np.minimum.reduce([
        np.ones_like(m), ratio(w2max, 2.0 * hd), ratio(w2max, 2.0 * hu),
        ratio(m, hd), ratio(2.0 * m, hd + hu), ratio(m + yq, hu)])
    s = np.clip(s, 0.0, 1.0)
    a_max = np.minimum(w2max - s * hd, w2max - s * hu)
    c_max = np.minimum(w2max - s * hu, a_max + 2.0 * yq)
    total = np.minimum(2.0 * m, a_max + c_max)
    a = np.maximum.reduce([s * hd, total - w2max + s * hu, 0.5 * total - yq])
    c = total - a
    g13 = np.where(up13, c, a)
    g24 = np.where(up13, a, c)
    w2 = np.stack([g13 - s * p, g24 + s * r, g13 + s * p, g24 - s * r], axis=1)
    w2 = np.clip(w2, 0.0, w2max)
    tol = 1e-9 * w2max
    saturated = ((s < 1.0) | (2.0 * m_cmd - total > tol) | (m_cmd < 0.0)
                 | (yq - 0.5 * (c - a) > tol))
    return np.sqrt(w2), saturated


def _random_wrenches(rng, params, n):
    wmax = params['omega_max']
    thrust = 4 * params['k_thrust'] * (rng.uniform(-0.1, 1.15, n) * wmax) ** 2
    thrust[: n // 10] *= -1.0
    scale = rng.choice([0.01, 0.1, 0.4, 2.0, 50.0], (n, 1)) * [1.0, 1.0, 0.4]
    torque = rng.normal(0.0, 1.0, (n, 3)) * scale
    torque[rng.random((n, 3)) < 0.05] = 0.0
    return thrust, torque


@pytest.mark.parametrize('params', [{}, {'omega_max': 800.0, 'k_thrust': 3.5e-6,
                                         'b_drag': 2e-7, 'arm_m': 0.17}])
def test_mix_kernel_matches_numpy_reference(params):
    rng = np.random.default_rng(5)
    p = ob.validate_params(params)
    thrust, torque = _random_wrenches(rng, p, 3000)
    thrust[:20] = np.nan
    torque[20:40, 0] = np.inf
    torque[40:60, 2] = -np.inf
    with np.errstate(invalid='ignore'):
        w_ref, sat_ref = _reference_mix(thrust, torque, p)
    w, sat = ob._mix(thrust, torque, p)
    assert 0.2 < sat_ref.mean() < 0.9  # both regimes exercised
    np.testing.assert_array_equal(sat, sat_ref)
    np.testing.assert_allclose(w, w_ref, rtol=1e-12, atol=0.0, equal_nan=True)
    np.testing.assert_array_equal(ob.mix(thrust, torque, p), w)
    # single-row broadcasting and python scalars / lists
    np.testing.assert_array_equal(ob.mix(thrust[100], torque[100:110], p),
                                  ob.mix(np.full(10, thrust[100]), torque[100:110], p))
    np.testing.assert_array_equal(ob.mix(float(thrust[100]), list(torque[100]), p),
                                  w[100:101])


def _reference_update(board_state, sticks, gyro, p):
    """Return (omega, thrust, torque, saturated) of the pre-numba Onboard.update."""
    last_s, last_g, rejected = board_state
    bad_s, bad_g = ~np.isfinite(sticks), ~np.isfinite(gyro)
    rejected += bad_s.sum(axis=1) + bad_g.sum(axis=1)
    sticks = np.where(bad_s, last_s, sticks)
    gyro = np.where(bad_g, last_g, gyro)
    last_s[:], last_g[:] = sticks, gyro
    sticks = np.clip(sticks, [-1.0, -1.0, 0.0, -1.0], 1.0)
    rate_cmd = np.array(p['rate_max_rad_s']) * sticks[:, [0, 1, 3]]
    alpha = np.array(p['rate_gain_1_s']) * (rate_cmd - gyro)
    torque = np.array([p['ixx'], p['iyy'], p['izz']]) * alpha
    thrust = 4.0 * p['k_thrust'] * (sticks[:, 2] * p['omega_max']) ** 2
    omega, saturated = _reference_mix(thrust, torque, p)
    return omega, thrust, torque, saturated


def test_update_kernel_matches_numpy_reference():
    rng = np.random.default_rng(6)
    n = 2000
    board = ob.Onboard(P, n)
    state = (np.zeros((n, 4)), np.zeros((n, 3)), np.zeros(n, dtype=np.int64))
    previous = []
    for _ in range(5):
        sticks = rng.uniform(-1.3, 1.3, (n, 4))
        sticks[:, 2] = rng.uniform(-0.2, 1.2, n)
        gyro = rng.normal(0.0, 2.0, (n, 3))
        sticks[rng.random((n, 4)) < 0.05] = np.nan
        gyro[rng.random((n, 3)) < 0.05] = np.inf
        w = board.update(sticks, gyro)
        w_ref, t_ref, tau_ref, sat_ref = _reference_update(state, sticks, gyro, P)
        np.testing.assert_allclose(w, w_ref, rtol=1e-12, atol=0.0)
        np.testing.assert_allclose(board.thrust, t_ref, rtol=1e-12, atol=0.0)
        np.testing.assert_allclose(board.torque, tau_ref, rtol=1e-12, atol=0.0)
        np.testing.assert_array_equal(board.saturated, sat_ref)
        np.testing.assert_array_equal(board.rejected, state[2])
        assert board.saturated.any() and not board.saturated.all()
        previous.append((w, w.copy()))
    for w, w_copy in previous:  # each call returns its own array
        np.testing.assert_array_equal(w, w_copy)


def test_update_accepts_views_lists_and_float32():
    rng = np.random.default_rng(7)
    state = rng.normal(0.0, 0.5, (3, 17))   # gyro as a strided column slice of a state
    sticks = np.column_stack([rng.uniform(-1, 1, (3, 2)), np.full(3, 0.6),
                              rng.uniform(-1, 1, 3)])
    a, b = ob.Onboard(P, 3), ob.Onboard(P, 3)
    w = a.update(sticks.astype(np.float32), state[:, 10:13])
    w_ref = b.update(sticks.astype(np.float32).astype(float), state[:, 10:13].copy())
    np.testing.assert_array_equal(w, w_ref)
    one = ob.Onboard(P)
    w1 = one.update(list(sticks[0].astype(np.float32)), list(state[0, 10:13]))
    assert w1.shape == (1, 4) and one.torque.shape == (1, 3) and one.thrust.shape == (1,)
    np.testing.assert_array_equal(w1[0], w[0])
    with pytest.raises(ValueError):
        one.update(sticks, state[:, 10:13])
