import math

import numpy as np
import pytest
import scipy.signal as sig

from autopilot.control import Biquad, Pid, RateLimiter, bessel2_lowpass


def test_pid_components_and_derivative_on_measurement():
    pid = Pid(2.0, 0.5, 1.0, -10, 10)
    out = pid.step(1.0, 0.0, 0.1, meas_rate=0.3)
    assert pid.p == 2.0 and pid.i == pytest.approx(0.05) and pid.d == pytest.approx(-0.3)
    assert out == pytest.approx(2.0 + 0.05 - 0.3)
    # a set-point step gives no derivative kick: d acts on the measurement only
    pid2 = Pid(1.0, 0.0, 5.0, -10, 10)
    pid2.step(0.0, 3.0, 0.1)
    pid2.step(5.0, 3.0, 0.1)
    assert pid2.d == 0.0


def test_pid_anti_windup_freezes_integrator_while_saturated():
    pid = Pid(1.0, 1.0, 0.0, -1.0, 1.0)
    for _ in range(100):
        pid.step(5.0, 0.0, 0.1)
    assert pid.out == 1.0 and pid.saturated
    assert pid.i < 0.2       # integrated only until the output saturated
    # it recovers at once when the error reverses
    pid.step(-0.5, 0.0, 0.1)
    assert pid.out < 1.0


def test_pid_bumpless_reset_and_nonfinite_rejected():
    pid = Pid(1.0, 0.1, 0.0, -5, 5)
    pid.reset(output=2.0)
    assert pid.step(0.0, 1.0, 0.1) == pytest.approx(2.0)
    before = pid.out
    assert pid.step(float("nan"), 1.0, 0.1) == before and pid.rejected == 1
    assert pid.step(1.0, float("inf"), 0.1) == before and pid.rejected == 2


def test_rate_limiter():
    r = RateLimiter(1.0)
    assert [r.step(10.0, 0.5) for _ in range(3)] == [0.5, 1.0, 1.5]
    assert r.step(float("nan"), 0.5) == 1.5


@pytest.mark.parametrize("wc,dt", [(0.01, 0.1), (0.1, 0.1), (0.5, 0.02)])
def test_bessel_matches_scipy(wc, dt):
    bq = bessel2_lowpass(wc, dt)
    b, a = sig.bessel(2, wc, analog=True, norm="phase")
    w = np.array([0.1, 0.5, 1.0, 2.0]) * wc
    _, h = sig.freqs(b, a, w)
    z = np.exp(1j * w * dt)
    hd = (bq.b0 + bq.b1 / z + bq.b2 / z**2) / (1 + bq.a1 / z + bq.a2 / z**2)
    # bilinear pre-warped at wc: exact at wc, within 0.5 % below it at these sample rates
    assert np.allclose(np.abs(hd), np.abs(h), rtol=5e-3)
    assert abs(np.angle(hd[2]) - (-math.pi / 2)) < 1e-6


def test_biquad_step_response_and_reset():
    bq = bessel2_lowpass(0.1, 0.1)
    y = [bq.step(1.0) for _ in range(2000)]
    assert y[-1] == pytest.approx(1.0, abs=1e-6)
    assert max(y) < 1.01          # Bessel: at most a trace of overshoot (0.4 % for 2nd order)
    bq.reset(3.0)
    assert bq.step(3.0) == pytest.approx(3.0)
    f = Biquad(1, 0, 0, 0, 0)
    assert f.step(float("nan")) == 0.0
