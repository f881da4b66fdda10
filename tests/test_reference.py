"""The command generator ``reference_update`` (docs/reference.md) against hand-written oracles.

Unlimited, a channel is ``(s + w)^5 r = w^5 sp``: from rest, a set-point step ``A`` gives
``r = A (1 - e^{-wt} sum_{k<5} (wt)^k / k!)`` and ``r^(n) = A w^n d^{n-1}/dt^{n-1}
[(wt)^4 e^{-wt} / 4!] / w^(n-1)``, written out here. Limited: ``|r'| <= rate`` and
``thb_c`` stays in ``[thb_min, thb_max]``, the fourth derivative changes by O(dt) a sample.
"""
import math

import numpy as np
import pytest

import generated as gen
import heli3dof
from studies.reference.cbuild import call_c
from studies.reference.compare import assert_close
from tests.rig_c import ptr, rig_libs

DT = 1e-3


def run(setpoints, q, ref0=None):
    """Rows of ref, one per sample, for a set-point per sample (N, 2)."""
    ref = np.zeros(10) if ref0 is None else np.array(ref0, float)
    out = []
    for sp in setpoints:
        ref = gen.reference_update(ref, sp, q)
        out.append(ref)
    return np.array(out)


def hand_step(a, w, t):
    """r, r', ..., r'''' of w^5 / (s + w)^5 for a step of size a, from rest."""
    x = w * t
    e = np.exp(-x)
    r = a * (1 - e * (1 + x + x**2 / 2 + x**3 / 6 + x**4 / 24))
    # h = w x^4 e / 24 is r'; its derivatives by the product rule, by hand
    d1 = a * w * x**4 / 24 * e
    d2 = a * w**2 * (x**3 / 6 - x**4 / 24) * e
    d3 = a * w**3 * (x**2 / 2 - x**3 / 3 + x**4 / 24) * e
    d4 = a * w**4 * (x - 3 * x**2 / 2 + x**3 / 2 - x**4 / 24) * e
    return np.stack([r, d1, d2, d3, d4], axis=-1)


def test_linear_step_is_the_fifth_order_chain():
    """No limit active: each of the ten entries equals the closed form (RK4: measured 1e-12
    of the entry's scale)."""
    f_psi, f_th = 0.8, 1.5
    q = heli3dof.reference_settings(f_psib=f_psi, f_thb=f_th, rate_psib=50.0, rate_thb=50.0)
    sp = np.array([0.2, -0.1])
    got = run(np.tile(sp, (3000, 1)), q)
    t = np.arange(1, 3001) * DT
    for ch, (a, f) in enumerate(((sp[0], f_psi), (sp[1], f_th))):
        w = 2 * np.pi * f
        want = hand_step(a, w, t)
        scale = abs(a) * w ** np.arange(5)
        err = np.abs(got[:, 5 * ch:5 * ch + 5] - want) / scale
        assert err.max() < 1e-8, err.max(axis=0)


def test_final_value_and_limits():
    """From rest to (1.0, 0.3) rad and to an elevation beyond the range: the command settles
    at the (clamped) set-point, never exceeds the rate limits, stays in range."""
    q = heli3dof.reference_settings(f_psib=0.5)          # 0.5 Hz, 0.5 and 0.3 rad/s, +-27.5 deg
    for target in ((1.0, 0.3), (-2.0, 0.9), (0.5, -0.9)):
        got = run(np.tile(target, (20000, 1)), q)
        lo, hi = q[5], q[6]
        want = np.array([target[0], 0, 0, 0, 0, min(max(target[1], lo), hi), 0, 0, 0, 0])
        assert_close(got[-1], want, 1e-9)
        assert np.abs(got[:, 1]).max() <= q[3] * (1 + 1e-12)
        assert np.abs(got[:, 6]).max() <= q[4] * (1 + 1e-12)
        assert got[:, 5].min() >= lo - 1e-12 and got[:, 5].max() <= hi + 1e-12
    # the rate limit is met and nearly reached: 0.93 of it (a step overshoot of 6.6 % / GAMMA)
    assert np.abs(run(np.tile((3.0, 0.0), (8000, 1)), q)[:, 1]).max() > 0.9 * q[3]


def test_gamma_is_the_l1_norm_of_the_inner_chain():
    from scipy import signal
    t = np.linspace(0, 40, 400001)
    _, h = signal.impulse(([5.0], [1, 5, 10, 10, 5]), T=t)
    gamma = np.sum(np.abs(h[1:]) + np.abs(h[:-1])) / 2 * (t[1] - t[0])
    assert abs(gamma - 1.14801995) < 1e-6
    from derive.emit.reference_functions import GAMMA
    assert gamma <= GAMMA < gamma + 1e-4


def set_point_stream(n, seed=3):
    """Set-points jumping every 1.5 s, some beyond the range."""
    rng = np.random.default_rng(seed)
    return np.repeat(rng.uniform(-1.5, 1.5, (n // 1500 + 1, 2)), 1500, axis=0)[:n]


def test_entries_are_derivatives_of_each_other():
    """Under jumping set-points and active limits, entry k+1 is the time derivative of entry
    k (central differences: O(dt^2) of the derivative two orders up, large where a limit
    engages; a wrong order is off by 100 %; the samples next to a
    set-point jump, where the fifth derivative jumps, are left out)."""
    q = heli3dof.reference_settings(f_psib=1.0, f_thb=2.0)
    got = run(set_point_stream(12000), q)
    mid = np.arange(1, len(got) - 1)
    smooth = np.abs((mid + 1) % 1500 - 1) > 2
    for ch in (0, 5):
        for k in range(4):
            num = (got[2:, ch + k] - got[:-2, ch + k]) / (2 * DT)
            scale = np.abs(got[:, ch + k + 1]).max()
            err = np.abs(num - got[1:-1, ch + k + 1])[smooth]
            assert err.max() < 1e-3 * scale, (ch, k, err.max() / scale)   # measured 2.3e-4


def test_fourth_derivative_is_continuous():
    """The largest change of r'''' per sample falls with dt (bounded fifth derivative):
    halving dt halves it."""
    jumps = []
    for dt in (1e-3, 5e-4):
        q = heli3dof.reference_settings(dt=dt, f_psib=1.0, f_thb=2.0)
        stream = np.repeat(set_point_stream(12000), int(round(1e-3 / dt)), axis=0)
        got = run(stream, q)
        jumps.append(np.abs(np.diff(got[:, [4, 9]], axis=0)).max(axis=0))
    ratio = jumps[1] / jumps[0]
    assert np.all((0.45 < ratio) & (ratio < 0.55)), ratio


def test_bad_settings():
    q = heli3dof.reference_settings()
    for k, v in ((0, 0.0), (1, 0.0), (2, 60.0), (3, 0.0), (4, -1.0), (5, 1.0)):
        bad = q.copy()
        bad[k] = v
        with pytest.raises(ValueError, match="q\\[0\\] \\(dt\\) must be > 0"):
            gen.reference_update(np.zeros(10), [0.0, 0.0], bad)
        assert gen.reference_update_status(np.zeros(10), [0.0, 0.0], bad) == gen.E_PARAM
    assert gen.reference_update_status(np.zeros(10), [np.nan, 0.0], q) == gen.E_NONFINITE
    for kw, text in (({"f_thb": 0.0}, "f_thb must be in"), ({"rate_psib": -1.0}, "rate_psib"),
                     ({"thb_min": 1.0}, "thb_min <= thb_max"), ({"dt": math.inf}, "finite")):
        with pytest.raises(ValueError, match=text):
            heli3dof.reference_settings(**kw)
    assert gen.REFERENCE_NQ == 7 == len(q)
    assert dict(zip(gen.REFERENCE_Q_NAMES, q)) == {
        "dt": 1e-3, "f_psib": 0.2, "f_thb": 0.5, "rate_psib": 0.5, "rate_thb": 0.3,
        "thb_min": -math.radians(27.5), "thb_max": math.radians(27.5)}


@pytest.mark.parametrize("prec", ["double", "float"])
def test_c_matches_numpy(prec, tmp_path):
    fns, dt = rig_libs(tmp_path)[prec]
    rng = np.random.default_rng(9)
    ref = rng.uniform(-1, 1, (300, 10))
    sp = rng.uniform(-1, 1, (300, 2))
    q = np.tile(heli3dof.reference_settings(f_psib=2.0, f_thb=3.0), (300, 1))
    q[:2, 0] = [-1.0, np.nan]
    out, status = call_c(fns["reference_update"], 10, ref, sp, q, dtype=dt)
    np.testing.assert_array_equal(status, gen.reference_update_status(ref, sp, q))
    assert list(status[:2]) == [gen.E_PARAM, gen.E_NONFINITE] and np.all(out[:2] == 0)
    want = gen.reference_update(ref[2:], sp[2:], q[2:])
    # float: the fifth derivative holds w^5 (sp - r), w^5 = 2.4e6 at 3 Hz, times a float
    # rounding of r (6e-8), times dt: up to 1.4e-4 on the fourth derivative (measured 2.5e-5)
    assert_close(out[2:], want, 1e-14 if prec == "double" else 2e-4)
    r = np.ascontiguousarray(ref[5], dtype=dt)
    args = [np.ascontiguousarray(v[5], dtype=dt) for v in (sp, q)]
    assert fns["reference_update"](ptr(r), *map(ptr, args), ptr(r)) == 0   # ref_next aliases ref
    assert_close(r, out[5], 0.0 if prec == "double" else 1e-6)
