"""The emitted estimators (docs/estimator.md) against hand-written references.

Observer ``estimator_update``: per axis, the plant's acceleration (Eqs. 1-3, written out
here by hand) held over the step, then the correction with ``L1 = 4 zeta a / D`` and
``L2 / dt = w^2 dt / D`` (``a = w dt / 2``, ``D = 1 + 2 zeta a + a^2``): its error obeys
``z^2 + c1 z + c0``, the Tustin image of ``s^2 + 2 zeta w s + w^2``. Differentiator: the
Tustin step of ``yf'' = w^2 (y - yf) - 2 zeta w yf'``, whose steady state on a ramp
``r t`` is the rate ``r`` exactly with the filtered angle ``2 zeta r / w - r dt / 2`` behind.

Rotor lag (``q``'s ``motor_lag = tau``, ``s``'s last three entries): the delivered inputs
move towards the written ``u`` by ``beta``, Tustin's ``(2c - 1) / (2c + 1)`` of ``c = tau / dt``
(0 below half a sample), the observer's plant step takes their mean ``c (1 - beta)`` of
the way from ``u``, and ``lag_command`` writes ``d + (tau / lag_follow) (u - d)``.
"""
import numpy as np
import pytest

import generated as gen
import heli3dof
from studies.reference.cbuild import call_c
from studies.reference.compare import assert_close
from tests.rig_c import ptr, rig_libs

P = np.array(heli3dof.LAB_P)
DT = 1e-3


def hand_accelerations(x, u, p):
    """Eqs. 1-3: psi'' = -u_s sin phi + eps u_d cos phi, theta'' = u_s cos phi + eps u_d sin phi
    - Omega2, phi'' = u_d."""
    eps, om2, phi = p[..., 0], p[..., 1], x[..., 4]
    us, ud = u[..., 0], u[..., 1]
    return np.stack([-us * np.sin(phi) + eps * ud * np.cos(phi),
                     us * np.cos(phi) + eps * ud * np.sin(phi) - om2, ud], axis=-1)


def hand_gains(q):
    """(w, L1, L2/dt) per axis, shapes (..., 3)."""
    dt, f, zeta = q[..., :1], q[..., 1:4], q[..., 4:5]
    w = 2 * np.pi * f
    a = w * dt / 2
    den = 1 + 2 * zeta * a + a * a
    return w, 4 * zeta * a / den, w * w * dt / den


def hand_lag(s, u, q):
    """(delivered inputs at the next sample, their mean over the sample, the lag's s_next)."""
    c = q[..., 5:6] / q[..., :1]
    beta = np.where(c <= 0.5, 0.0, (2 * c - 1) / (2 * c + 1))
    last = np.where(s[..., 8:9] > 0, s[..., 6:8], u)
    nxt = u + (last - u) * beta
    return nxt, u + (last - u) * c * (1 - beta), np.concatenate(
        [nxt, np.ones_like(nxt[..., :1])], axis=-1)


def hand_observer(s, y, u, p, q):
    dt = q[..., :1]
    ang, rate = s[..., 0:6:2], s[..., 1:6:2]
    _, mean, lag = hand_lag(s, u, q)
    acc = hand_accelerations(s, mean, p)
    pred, rate_pred = ang + dt * rate + dt * dt / 2 * acc, rate + dt * acc
    _, l1, l2 = hand_gains(q)
    out = np.empty(s.shape[:-1] + (6,))
    out[..., 0::2], out[..., 1::2] = pred + l1 * (y - pred), rate_pred + l2 * (y - pred)
    return np.concatenate([out, lag], axis=-1), out


def hand_lag_command(u, s, q):
    tau, follow = q[..., 5:6], q[..., 6:7]
    last = np.where(s[..., 8:9] > 0, s[..., 6:8], u)
    return np.where(tau > follow, last + tau / follow * (u - last), u)


def hand_differentiator(s, y, u, q):
    dt, zeta = q[..., :1], q[..., 4:5]
    w, _, _ = hand_gains(q)
    yf, vf = s[..., 0:6:2], s[..., 1:6:2]
    # (I - A dt/2) d = A dt (z - y e1), A = [[0, 1], [-w^2, -2 zeta w]], solved by hand
    m = np.array([[0 * w, 1 + 0 * w], [-w * w, -2 * zeta * w]])
    lhs = np.eye(2)[:, :, None, None] - m * dt / 2
    rhs = np.einsum("ij...,j...->i...", m * dt, np.stack([yf - y, vf]))
    det = lhs[0, 0] * lhs[1, 1] - lhs[0, 1] * lhs[1, 0]
    d0 = (lhs[1, 1] * rhs[0] - lhs[0, 1] * rhs[1]) / det
    d1 = (lhs[0, 0] * rhs[1] - lhs[1, 0] * rhs[0]) / det
    s_next, xhat = np.empty(s.shape[:-1] + (6,)), np.empty(s.shape[:-1] + (6,))
    s_next[..., 0::2], s_next[..., 1::2] = yf + d0, vf + d1
    xhat[..., 0::2], xhat[..., 1::2] = y, vf + d1
    return np.concatenate([s_next, hand_lag(s, u, q)[2]], axis=-1), xhat


def samples(n, seed=1):
    rng = np.random.default_rng(seed)
    x = np.c_[rng.uniform(-3, 3, n), rng.uniform(-2, 2, n), rng.uniform(-0.5, 0.5, n),
              rng.uniform(-2, 2, n), rng.uniform(-1, 1, n), rng.uniform(-2, 2, n)]
    y = x[:, ::2] + rng.normal(0, 0.01, (n, 3))
    u = np.c_[rng.uniform(0, 3, n), rng.uniform(-3, 3, n)]
    dt = rng.uniform(2e-4, 5e-3, n)
    tau = np.where(rng.random(n) < 0.3, 0.0, rng.uniform(0, 0.5, n))   # a third without lag
    q = np.c_[dt, rng.uniform(0.5, 60, (n, 3)), rng.uniform(0.3, 2, n), tau,
              dt * rng.uniform(2, 50, n)]
    p = np.tile(P, (n, 1))
    p[:, :2] = np.c_[rng.uniform(-0.1, 0.1, n), rng.uniform(0.3, 3, n)]
    s = np.c_[x, u + rng.normal(0, 0.5, (n, 2)), (rng.random(n) < 0.8).astype(float)]
    return s, y, u, p, q


def test_observer_and_differentiator_are_the_documented_steps():
    s, y, u, p, q = samples(400)
    s_next, xhat = gen.estimator_update(s, y, u, p, q)
    want_next, want_hat = hand_observer(s, y, u, p, q)
    assert_close(s_next, want_next, 1e-12)
    np.testing.assert_array_equal(s_next[:, :6], xhat)
    d_next, d_hat = gen.differentiator_update(s, y, u, p, q)
    want_next, want_hat = hand_differentiator(s, y, u, q)
    assert_close(d_next, want_next, 1e-12)
    assert_close(d_hat, want_hat, 1e-12)
    assert_close(gen.lag_command(u, s, q), hand_lag_command(u, s, q), 1e-12)
    for init in (gen.estimator_init, gen.differentiator_init):
        s0 = init(y, p, q)
        np.testing.assert_array_equal(s0[:, 0:6:2], y)
        assert np.all(s0[:, 1:6:2] == 0) and np.all(s0[:, 6:] == 0)


def test_without_lag_the_estimators_ignore_the_delivered_inputs():
    """motor_lag = 0: the observer steps with u itself (bit for bit, whatever s holds of the
    rotors), the delivered inputs become u, and lag_command returns u unchanged, as it does
    for any lag not longer than lag_follow."""
    s, y, u, p, q = samples(200, seed=2)
    q[:, 5] = 0.0
    s_next, _ = gen.estimator_update(s, y, u, p, q)
    other = s.copy()
    other[:, 6:] = [[40.0, -7.0, 1.0]]
    np.testing.assert_array_equal(gen.estimator_update(other, y, u, p, q)[0], s_next)
    np.testing.assert_array_equal(s_next[:, 6:8], u)
    q[:, 5] = q[:, 6] * np.linspace(0, 1, len(q))
    np.testing.assert_array_equal(gen.lag_command(u, s, q), u)


def test_the_delivered_inputs_follow_the_exact_lag():
    """Against exp(-t / tau) (not the emitted formula): a step of u seen through the
    estimator's lag state at 1 kHz, for lags from 2 to 500 samples, within Tustin's error
    (a backward-Euler step, tau + dt/2 in effect, is 0.37 dt / tau off: it fails), and the
    first update takes the delivered inputs as the u written."""
    for tau in (2e-3, 0.05, 1 / 6, 0.5):
        q = heli3dof.estimator_settings(dt=DT, motor_lag=tau)
        s = gen.estimator_init(np.zeros(3), P, q)
        s, _ = gen.estimator_update(s, np.zeros(3), np.zeros(2), P, q)
        np.testing.assert_array_equal(s[6:], [0.0, 0.0, 1.0])
        got = []
        for _ in range(int(3 * tau / DT)):
            s, _ = gen.estimator_update(s, np.zeros(3), np.array([1.0, -2.0]), P, q)
            got.append(s[6:8].copy())
        k = np.arange(1, len(got) + 1)[:, None]
        want = (1 - np.exp(-k * DT / tau)) * np.array([1.0, -2.0])
        c = tau / DT   # Tustin's exponent is 1 + 1/(12 c^2) times the true one
        np.testing.assert_allclose(np.array(got), want, rtol=0, atol=1 / (12 * c * c))


def test_lag_command_makes_the_delivered_inputs_follow_within_lag_follow():
    """The exact lag (exp) driven by lag_command's output, with one sample of delay as the
    rig loop has: the delivered input reaches a step of the law's u as 1 - exp(-t /
    lag_follow) would, not with the rotors' 1/6 s."""
    tau, follow = 1 / 6, 5e-3
    q = heli3dof.estimator_settings(dt=DT, motor_lag=tau, lag_follow=follow)
    s = gen.estimator_init(np.zeros(3), P, q)
    written, delivered = np.zeros(2), np.zeros(2)
    s, _ = gen.estimator_update(s, np.zeros(3), written, P, q)
    target, got = np.array([1.0, -0.5]), []
    for _ in range(60):
        cmd = gen.lag_command(target, s, q)
        delivered = written + (delivered - written) * np.exp(-DT / tau)
        s, _ = gen.estimator_update(s, np.zeros(3), written, P, q)
        written = cmd
        got.append(delivered.copy())
    got = np.array(got)
    assert np.all(np.abs(got[-1] - target) < 1e-3 * np.abs(target))     # 60 ms: 12 lag_follow
    t90 = np.argmax(np.abs(got[:, 0]) >= 0.9) * DT
    assert 1.5 * follow < t90 < 4 * follow                                 # ln 10 follow + delay


def tustin_poles(f, zeta, dt):
    s = 2 * np.pi * f * (-zeta + np.array([1, -1]) * 1j * np.sqrt(1 - zeta * zeta + 0j))
    return (1 + s * dt / 2) / (1 - s * dt / 2)


def test_yaw_error_obeys_the_tustin_polynomial():
    """At hover the yaw acceleration does not depend on (psi, psi'), so an initial yaw error
    evolves by a linear 2x2 recursion whose eigenvalues must be the Tustin images of the
    continuous poles (computed here from s, not from the gains)."""
    f, zeta = 7.0, 0.6
    q = heli3dof.estimator_settings(dt=DT, f_psi=f, f_theta=3.0, f_phi=3.0, zeta=zeta)
    x = np.zeros(6)
    u = np.array([P[1], 0.0])                       # hover: u_s = Omega2, u_d = 0
    s = np.r_[x + np.array([0.1, -0.5, 0, 0, 0, 0]), 0, 0, 0]
    errs = []
    for _ in range(6):
        s, _ = gen.estimator_update(s, x[::2], u, P, q)
        errs.append(s[:2].copy())
    e = np.array(errs)
    # e_{k+1} = M e_k with a 2x2 M: solve M from two steps, compare its eigenvalues
    m = np.linalg.solve(e[:2], e[1:3]).T
    assert_close(e[3] @ m.T, e[4], 1e-9)
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(m)),
                               np.sort_complex(tustin_poles(f, zeta, DT)), rtol=1e-9)


def model_trajectory(t_final, dt, x0, tau=0.0, sub=20):
    """The plant (Eqs. 1-3 by hand) under a smooth input, RK4 with ``sub`` substeps; the
    input is held over each sample as the estimator assumes, and with ``tau > 0`` the
    plant gets it through the rotor lag (delivered = the first input at the start)."""
    n = int(round(t_final / dt))
    x, xs, us, d = np.array(x0, float), [], [], None
    for k in range(n):
        t = k * dt
        u = np.array([P[1] + 0.5 * np.sin(2 * t), 0.8 * np.sin(3 * t) - 0.3 * x[4] - 0.4 * x[5]])
        d = u.copy() if d is None else d
        h = dt / sub
        for _ in range(sub):
            def fx(v):
                acc = hand_accelerations(v[:6], v[6:], P)
                lag = (u - v[6:]) / tau if tau > 0 else 0 * u
                return np.r_[v[1], acc[0], v[3], acc[1], v[5], acc[2], lag]
            z = np.r_[x, d if tau > 0 else u]
            k1 = fx(z); k2 = fx(z + h / 2 * k1); k3 = fx(z + h / 2 * k2); k4 = fx(z + h * k3)
            z = z + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            x, d = z[:6], z[6:]
        xs.append(x.copy()); us.append(u)
    return np.array(xs), np.array(us)


@pytest.fixture(scope="module")
def trajectory():
    return model_trajectory(3.0, DT, [0.2, 0.3, 0.1, -0.2, 0.2, 0.5])


@pytest.fixture(scope="module")
def lagged_trajectory():
    return model_trajectory(3.0, DT, [0.2, 0.3, 0.1, -0.2, 0.2, 0.5], tau=1 / 6)


@pytest.mark.parametrize("lagged", [False, True])
def test_observer_converges_on_the_models_own_trajectory(trajectory, lagged_trajectory, lagged):
    """From angles only: the error falls at the designed rate (|z| = sqrt(c0) per sample,
    e^{-zeta w t} in time) down to the floor of the held-acceleration model, whose
    acceleration error over a step (dt/2 times the jerk, about 1.5e-3 rad/s^2 here) leaves
    about 1.5e-3 / w^2 rad and 2 zeta / w times that in rad/s. Through a rotor lag of 1/6
    s that the observer knows, the same floors hold."""
    xs, us = lagged_trajectory if lagged else trajectory
    q = heli3dof.estimator_settings(f_psi=5.0, f_theta=5.0, f_phi=5.0,
                                    motor_lag=1 / 6 if lagged else 0.0)
    s = gen.estimator_init(xs[0, ::2] + 0.01, P, q)
    errs = []
    for k in range(1, len(xs)):
        s, xhat = gen.estimator_update(s, xs[k, ::2], us[k - 1], P, q)
        errs.append(np.abs(xhat - xs[k]))
    errs = np.array(errs)
    rate = 0.9 * 2 * np.pi * 5.0
    t = np.arange(1, len(xs)) * DT
    early = t < 0.3
    envelope = 2.0 * (1 + rate * t) * np.exp(-rate * t) + 1e-4
    assert np.all(errs[early].max(axis=1) <= envelope[early])   # 0.55 rad/s at most at first
    assert errs[t > 2.0, ::2].max() < 1e-5                      # angles: measured 2.5e-6 rad
    assert errs[t > 2.0, 1::2].max() < 5e-4                     # rates: measured 1.5e-4 rad/s


def test_an_observer_blind_to_the_lag_misses_the_floor(lagged_trajectory):
    """The oracle of the test above: without motor_lag the same observer on the lagged
    trajectory stays above its floors (the rates by over 1e-3 rad/s)."""
    xs, us = lagged_trajectory
    q = heli3dof.estimator_settings(f_psi=5.0, f_theta=5.0, f_phi=5.0)
    s = gen.estimator_init(xs[0, ::2], P, q)
    errs = []
    for k in range(1, len(xs)):
        s, xhat = gen.estimator_update(s, xs[k, ::2], us[k - 1], P, q)
        errs.append(np.abs(xhat - xs[k]))
    assert np.array(errs)[2000:, 1::2].max() > 1e-3


def test_differentiator_on_a_ramp():
    f, zeta, r = 20.0, 0.9, 0.7
    q = heli3dof.estimator_settings(dt=DT, f_psi=f, f_theta=f, f_phi=f, zeta=zeta)
    w = 2 * np.pi * f
    s = gen.differentiator_init(np.zeros(3), P, q)
    for k in range(1, 3001):
        y = r * k * DT * np.array([1.0, -0.5, 2.0])
        s, xhat = gen.differentiator_update(s, y, np.zeros(2), P, q)
    slope = r * np.array([1.0, -0.5, 2.0])
    np.testing.assert_allclose(xhat[1::2], slope, rtol=1e-9)
    np.testing.assert_array_equal(xhat[0::2], y)
    np.testing.assert_allclose(y - s[0:6:2], slope * (2 * zeta / w - DT / 2), rtol=1e-7)


def test_bad_settings_and_inputs():
    x, y, u, p, q = samples(1)
    for k, v in ((0, 0.0), (0, -1e-3), (1, 0.0), (2, 600.0), (3, -1.0), (4, 0.0), (4, 11.0),
                 (5, -1e-9), (6, 1.9 * q[0, 0])):
        bad = q[0].copy()
        bad[k] = v
        for fn in (gen.estimator_update, gen.differentiator_update):
            with pytest.raises(ValueError, match="q\\[0\\] \\(dt\\) must be > 0"):
                fn(x[0], y[0], u[0], p[0], bad)
            assert getattr(gen, fn.__name__ + "_status")(x[0], y[0], u[0], p[0], bad) == gen.E_PARAM
        assert gen.estimator_init_status(y[0], p[0], bad) == gen.E_PARAM
        assert gen.lag_command_status(u[0], x[0], bad) == gen.E_PARAM
    y_bad = y[0].copy()
    y_bad[2] = np.nan
    assert gen.estimator_update_status(x[0], y_bad, u[0], p[0], q[0]) == gen.E_NONFINITE
    with pytest.raises(ValueError, match="'y' has a non-finite entry"):
        gen.differentiator_update(x[0], y_bad, u[0], p[0], q[0])


def test_settings_builder():
    q = heli3dof.estimator_settings(dt=2e-3, f_phi=9.0)
    assert dict(zip(gen.ESTIMATOR_Q_NAMES, q)) == {"dt": 2e-3, "f_psi": 2.0, "f_theta": 2.0,
                                                  "f_phi": 9.0, "zeta": 0.9, "motor_lag": 0.0,
                                                  "lag_follow": 1e-2}
    assert heli3dof.estimator_settings(kind="differentiator")[1] == 20.0
    assert gen.ESTIMATOR_NS == 9 and gen.ESTIMATOR_NQ == 7 == len(q)
    for kw, text in (({"dt": 0.0}, "dt must be > 0"), ({"f_psi": 600.0}, "f_psi must be in"),
                     ({"zeta": float("nan")}, "zeta must be a finite"), ({"kind": "ekf"}, "kind"),
                     ({"motor_lag": -0.1}, "motor_lag must be a time"),
                     ({"lag_follow": 1e-3}, "lag_follow must be >= 2 dt")):
        with pytest.raises(ValueError, match=text):
            heli3dof.estimator_settings(**kw)


@pytest.fixture(scope="module")
def libs(tmp_path_factory):
    return rig_libs(tmp_path_factory.mktemp("estimator_c"))


@pytest.mark.parametrize("prec", ["double", "float"])
def test_c_lag_command_matches_numpy(prec, libs):
    fns, dt = libs[prec]
    s, _, u, _, q = samples(300, seed=5)
    q[:2, 0] = [0.0, np.nan]
    (got,), status = call_c(fns["lag_command"], (2,), u, s, q, dtype=dt)
    np.testing.assert_array_equal(status, gen.lag_command_status(u, s, q))
    assert list(status[:2]) == [gen.E_PARAM, gen.E_NONFINITE] and np.all(got[:2] == 0)
    assert_close(got[2:], gen.lag_command(u[2:], s[2:], q[2:]), 1e-14 if prec == "double" else 1e-5)


@pytest.mark.parametrize("prec", ["double", "float"])
@pytest.mark.parametrize("name", ["estimator_update", "differentiator_update"])
def test_c_matches_numpy(prec, name, libs):
    """Double: roundoff (measured identical); float: a rate is corrected by the gain
    w^2 dt / D (up to 700/s on these samples) times the angle error, whose float rounding is
    an ulp of a 3 rad angle (2.4e-7): up to 1.7e-4 rad/s (measured 2.4e-5)."""
    fns, dt = libs[prec]
    x, y, u, p, q = samples(300, seed=4)
    q[:3, 0] = [0.0, np.nan, 1e-3]
    y[2, 1] = np.inf
    (s_next, xhat), status = call_c(fns[name], (9, 6), x, y, u, p, q, dtype=dt)
    want_status = getattr(gen, name + "_status")(x, y, u, p, q)
    np.testing.assert_array_equal(status, want_status)
    assert list(status[:3]) == [gen.E_PARAM, gen.E_NONFINITE, gen.E_NONFINITE]
    assert np.all(s_next[:3] == 0) and np.all(np.isfinite(xhat))
    ok = status == 0
    want = getattr(gen, name)(x[ok], y[ok], u[ok], p[ok], q[ok])
    tol = 1e-14 if prec == "double" else 2e-4
    for got, exp in zip((s_next[ok], xhat[ok]), want):
        assert_close(got, exp, tol)
    # s_next may alias s; a NULL argument zeroes the outputs
    a = np.ascontiguousarray(x[5], dtype=dt)
    args = [np.ascontiguousarray(v[5], dtype=dt) for v in (y, u, p, q)]
    xh = np.empty(6, dtype=dt)
    assert fns[name](ptr(a), *map(ptr, args), ptr(a), ptr(xh)) == 0
    assert_close(a, s_next[5], 0.0 if prec == "double" else 1e-6)
    assert fns[name](ptr(a), None, *map(ptr, args[1:]), ptr(a), ptr(xh)) == gen.E_NULL
    assert np.all(a == 0) and np.all(xh == 0)
