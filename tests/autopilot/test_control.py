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


def test_thrust_brakes_only_beyond_the_margin():
    from autopilot.controllers import HydroplaneControl
    from autopilot.core import load_config

    c = HydroplaneControl(load_config())
    assert c.thrust_min < 0.0 and c.brake_margin == 0.05
    c.thrust_pid.reset(0.0)
    assert c.thrust(1.5, 1.54, 0.02) == 0.0          # 0.04 m/s over: drag slows it, no reverse thrust
    assert not c.braking
    out = c.thrust(1.5, 1.60, 0.02)                  # 0.1 m/s over: brakes
    assert c.braking and out < 0.0 and out >= c.thrust_min
    c.thrust(1.5, 1.52, 0.02)                        # still over: keeps braking (hysteresis)
    assert c.braking
    assert c.thrust(1.5, 1.49, 0.02) >= 0.0 and not c.braking


def test_gain_schedule_goes_with_the_inverse_square_of_speed():
    from autopilot.controllers import HydroplaneControl
    from autopilot.core import load_config

    cfg = load_config()
    c = HydroplaneControl(cfg)
    kp0 = cfg["depth"]["kp_deg_per_m"] * math.pi / 180.0
    c.schedule(1.0, 0.02)                            # first sample primes the filter
    assert c.scale == pytest.approx((1.5 / 1.0) ** 2, rel=0.01)
    # the depth loop's gains at most gain_schedule.depth_max_scale (2: its bow planes' 1 deg/s rate
    # limit set it hunting at x3.5, issue 36); pitch scales with the schedule itself
    assert c.depth_pid.kp == pytest.approx(kp0 * min(c.scale, cfg["gain_schedule"]["depth_max_scale"]))
    assert c.pitch_pid.kp == pytest.approx(cfg["pitch"]["kp"] * c.scale)
    # the heading: P not raised (heading_kp_exponent 0), D with (u_ref/u)^2
    assert c.heading_pid.kp == pytest.approx(cfg["heading"]["kp"])
    assert c.heading_pid.kd == pytest.approx(cfg["heading"]["kd"] * c.scale, rel=0.01)
    for _ in range(5000):
        c.schedule(3.0, 0.02)
    # (1.5/3)^2 = 0.25, bounded at 0.5; gains are re-set only on a change over 0.5 %
    assert c.scale == pytest.approx(cfg["gain_schedule"]["min_scale"], rel=0.005)
    off = HydroplaneControl(load_config(overrides={"gain_schedule": {"enabled": False}}))
    off.schedule(0.8, 0.02)
    assert off.scale == 1.0 and off.depth_pid.kp == pytest.approx(kp0)


def test_x_mixing_keeps_the_pitch_share_first_at_the_limit():
    """fins.mix pitch_first: a diagonal asked for more than the limit keeps the pitch share and the
    heading gets what is left; thesis: each diagonal clipped alone (Eqs. 3.3-3.4), and a saturated
    turn takes the pitch share with it. Below the limit both are the same."""
    from autopilot.controllers import DEG, HydroplaneControl
    from autopilot.core import load_config

    first = HydroplaneControl(load_config())
    thesis = HydroplaneControl(load_config(overrides={"fins": {"mix": "thesis"}}))
    lim = 20 * DEG
    for c in (first, thesis):
        f = [0.0] * 6
        c.mix(f, 0.0, 5 * DEG, 8 * DEG)                       # within the limit: Eqs. 3.3-3.4
        assert f[2] == f[3] == pytest.approx(13 * DEG) and f[4] == f[5] == pytest.approx(-3 * DEG)
    f = [0.0] * 6
    first.mix(f, 0.0, -15 * DEG, 20 * DEG)                    # diving turn: 35 deg asked of a diagonal
    assert 0.5 * (f[2] + f[4]) == pytest.approx(-15 * DEG)    # the pitch share kept ...
    assert 0.5 * (f[2] - f[4]) == pytest.approx(5 * DEG)      # ... heading the 5 deg left
    assert max(abs(x) for x in f) <= lim + 1e-12
    thesis.mix(f, 0.0, -15 * DEG, 20 * DEG)
    assert f[2] == pytest.approx(5 * DEG) and f[4] == pytest.approx(-lim)
    assert 0.5 * (f[2] + f[4]) == pytest.approx(-7.5 * DEG)   # half the pitch share lost to the turn
    f = [0.0] * 6
    # pitch alone past the limit: the heading keeps fins.yaw_reserve_deg (3 deg) of each diagonal
    # (issue 36: at 0.8 m/s pitch took all four stern fins for 880 s and the heading froze) ...
    first.mix(f, 0.0, -30 * DEG, 10 * DEG)
    assert 0.5 * (f[2] - f[4]) == pytest.approx(3 * DEG) and 0.5 * (f[2] + f[4]) == pytest.approx(-17 * DEG)
    assert max(abs(x) for x in f) <= lim + 1e-12
    first.mix(f, 0.0, -30 * DEG, 1 * DEG)                     # ... no more than it asks for
    assert 0.5 * (f[2] - f[4]) == pytest.approx(1 * DEG) and 0.5 * (f[2] + f[4]) == pytest.approx(-19 * DEG)
    none = HydroplaneControl(load_config(overrides={"fins": {"yaw_reserve_deg": 0.0}}))
    none.mix(f, 0.0, -30 * DEG, 10 * DEG)                     # without the reserve: no heading left
    assert f[2:] == [pytest.approx(-lim)] * 4
