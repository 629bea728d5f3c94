"""The minimum-altitude failsafe looks ahead at the rate the seabed is closing."""

from autopilot.core import Autopilot, load_config
from sil.bench import _NullPort


def _descend(lead_s: float, start_m: float = 10.0, rate_m_s: float = 0.6, floor_m: float = 0.0,
             look_ahead: bool = True) -> float | None:
    """Altimeter pings at 10 Hz over a seabed closing at ``rate_m_s`` (levelling off at ``floor_m``):
    the altitude at which the check first says too close, or None."""
    ap = Autopilot(load_config(overrides={"failsafe": {"min_altitude_lead_s": lead_s}}), _NullPort(), lockstep=True)
    s, fs = ap.sensors, ap.failsafes
    s.roll = s.pitch = 0.0
    s.invalid = 0
    alt = start_m
    for k in range(400):
        s.t_altitude = k * 100_000
        s.altitude_range = alt
        s.derive()
        if fs._too_close(look_ahead):
            return alt
        alt = max(floor_m, alt - rate_m_s * 0.1)
    return None


def test_closing_seabed_trips_ahead_of_the_threshold():
    # 1.5 m + 0.6 m/s x 5 s = 4.5 m once the 2 s filter has the rate; just under while it still lags
    trip = _descend(lead_s=5.0)
    assert trip is not None and 4.0 <= trip <= 4.5, trip


def test_bare_threshold_when_lead_is_zero():
    trip = _descend(lead_s=0.0)
    assert trip is not None and 1.4 <= trip < 1.5, trip


def test_keeping_altitude_leaves_the_seabed_to_the_floor_first():
    # in altitude hold the failsafe is the last line, at the bare threshold
    trip = _descend(lead_s=5.0, look_ahead=False)
    assert trip is not None and 1.4 <= trip < 1.5, trip


def test_holding_altitude_above_the_minimum_does_not_trip():
    # a depth hold levelling off at 3 m over the seabed after closing at 0.25 m/s:
    # 3 m - 0.25 m/s x 5 s stays clear of 1.5 m while the filtered rate decays
    assert _descend(lead_s=5.0, start_m=7.0, rate_m_s=0.25, floor_m=3.0) is None


def test_an_invalid_ping_resets_the_rate():
    ap = Autopilot(load_config(), _NullPort(), lockstep=True)
    s, fs = ap.sensors, ap.failsafes
    s.roll = s.pitch = 0.0
    s.invalid = 0
    for k in range(50):
        s.t_altitude = k * 100_000
        s.altitude_range = 20.0 - 0.6 * 0.1 * k
        s.derive()
        fs._too_close()
    assert fs.alt_rate < -0.5
    s.altitude_range = -1.0                # no echo
    s.derive()
    assert fs._too_close() is False and fs.alt_rate == 0.0
