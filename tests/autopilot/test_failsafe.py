"""The minimum-altitude failsafe looks ahead at the rate the seabed is closing."""

import math

from autopilot.core import Autopilot, load_config
from sil.bench import _NullPort


def _descend(lead_s: float, start_m: float = 10.0, rate_m_s: float = 0.6, floor_m: float = 0.0,
             look_ahead: bool = True, u: float = 0.0) -> float | None:
    """Altimeter pings at 10 Hz over a seabed closing at ``rate_m_s`` (levelling off at ``floor_m``):
    the altitude at which the check first says too close, or None."""
    ap = Autopilot(load_config(overrides={"failsafe": {"min_altitude_lead_s": lead_s}}), _NullPort(), lockstep=True)
    s, fs = ap.sensors, ap.failsafes
    s.roll = s.pitch = 0.0
    s.u = u
    s.mark_valid()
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


def test_the_lead_is_at_least_the_time_to_pitch_to_the_climb_that_stops_the_closing():
    """issue 37: a 15 deg rise at 1.5 m/s closes 0.40 m/s; the pitch loop (3 s lag, 1 deg/s) needs
    3 + 15.5 = 18.5 s to match it, more than the configured 12 s: it trips at ~1.5 + 0.4 x 18.5 =
    8.9 m (less the rate filter's lag), not at 1.5 + 0.4 x 12 = 6.3 m."""
    rate = 1.5 * math.tan(math.radians(15.0))
    trip = _descend(lead_s=12.0, start_m=20.0, rate_m_s=rate, u=1.5)
    assert trip is not None and 8.0 <= trip <= 9.0, trip
    # below 0.3 m/s the planes give no climb: the configured lead alone (1.5 + 0.4 x 12 = 6.3 m)
    trip = _descend(lead_s=12.0, start_m=20.0, rate_m_s=rate, u=0.2)
    assert trip is not None and 5.6 <= trip <= 6.3, trip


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
    s.mark_valid()
    for k in range(50):
        s.t_altitude = k * 100_000
        s.altitude_range = 20.0 - 0.6 * 0.1 * k
        s.derive()
        fs._too_close()
    assert fs.alt_rate < -0.5
    s.altitude_range = -1.0                # no echo
    s.derive()
    assert fs._too_close() is False and fs.alt_rate == 0.0


def _ap(**over):
    ap = Autopilot(load_config(overrides=over or None), _NullPort(), lockstep=True)
    s = ap.sensors
    s.mark_valid()
    s.t_rx = s.t_depth = s.t_attitude = s.t_altitude = s.t_tanks = 0
    for i in range(2):
        s.tank_p_air[i], s.tank_p_charge[i], s.tank_water[i] = 500e3, 30e6, 0.030
    return ap


def test_a_pump_used_in_bursts_is_found_degraded_within_10_s():
    from autopilot.failsafe import VBS_NO_FLOW, VBS_PUMP
    ap = _ap()
    fs, s, tank = ap.failsafes, ap.sensors, ap.vbs.tanks[0]
    now = 0
    # 3 s of pumping with no flow, then 5 s of free flow (which moves water), over and over: the
    # 20 s continuous no-flow check never sees 20 s in a row
    while now < 60_000_000 and not fs.latched & VBS_PUMP:
        phase = (now // 100_000) % 80
        pumping = phase < 30
        tank.pump_dir, tank.pump_level = (1, 0.5) if pumping else (0, 0.0)
        s.tank_flow[0] = 0.0 if pumping else 5e-5
        s.t_rx = s.t_depth = s.t_attitude = s.t_altitude = s.t_tanks = now
        ap.now_us = now
        fs.check(now)
        now += 100_000
    assert fs.latched & VBS_PUMP and not fs.latched & VBS_NO_FLOW
    # 10 s of pumping in all, spread over four bursts (3 + 3 + 3 + 1 s) and 3 free-flow intervals
    assert 10_000_000 + 3 * 5_000_000 <= now <= 10_000_000 + 3 * 5_000_000 + 300_000, now
    assert ap.vbs.hold                              # planes_only: the VBS holds, nothing surfaces
    assert ap.mode is not ap.surface_mode and not ap.vbs.blow


def test_depth_loss_needs_saturated_planes_and_the_vehicle_going_away():
    from autopilot.failsafe import DEPTH_LOSS
    ap = _ap()
    fs, s, t = ap.failsafes, ap.sensors, ap.targets
    ap.hold_depth(50.0)
    t.use_depth, t.planes_enabled, t.depth = True, True, 50.0
    lim = ap.ctl.fin_limit
    now = 0
    depth = 56.0                                     # 6 m too deep and sinking 0.05 m/s
    while now < 14_000_000:
        s.depth, ap.ctl.alpha_f, s.z_rate = depth, lim, 0.05     # planes full up, sinking
        s.t_rx = s.t_depth = s.t_attitude = s.t_altitude = s.t_tanks = now
        fs.check(now)
        depth += 0.005
        now += 100_000
    assert not fs.latched & DEPTH_LOSS               # 14 s: not yet (time_s 15)
    for _ in range(20):
        s.depth, ap.ctl.alpha_f, s.z_rate = depth, lim, 0.05
        s.t_rx = s.t_depth = s.t_attitude = s.t_altitude = s.t_tanks = now
        fs.check(now)
        depth += 0.005
        now += 100_000
    assert fs.latched & DEPTH_LOSS and ap.vbs.blow and ap.mode is ap.surface_mode


def test_depth_loss_not_while_recovering():
    from autopilot.failsafe import DEPTH_LOSS
    ap = _ap()
    fs, s, t = ap.failsafes, ap.sensors, ap.targets
    ap.hold_depth(50.0)
    t.use_depth, t.planes_enabled, t.depth = True, True, 50.0
    depth, now = 70.0, 0
    while now < 60_000_000:                          # 20 m deep, planes saturated, rising 0.1 m/s
        s.depth, ap.ctl.alpha_f, s.z_rate = depth, ap.ctl.fin_limit, -0.1
        s.t_rx = s.t_depth = s.t_attitude = s.t_altitude = s.t_tanks = now
        fs.check(now)
        depth -= 0.01
        now += 100_000
    assert not fs.latched & DEPTH_LOSS


def _depth_loss_run(depth0: float, rate: float, af: float, a_pitch: float, pitch: float, seconds: float,
                    rising: bool = True):
    from autopilot.failsafe import DEPTH_LOSS
    ap = _ap(failsafe={"depth_loss": {"rising": rising}})
    fs, s, t = ap.failsafes, ap.sensors, ap.targets
    ap.hold_depth(150.0)
    t.use_depth, t.planes_enabled, t.depth = True, True, 150.0
    s.u = 0.8
    depth, now = depth0, 0
    while now < int(seconds * 1e6):
        s.depth, s.z_rate, s.pitch = depth, rate, pitch
        ap.ctl.alpha_f, ap.ctl.alpha_pitch = af, a_pitch
        s.t_rx = s.t_depth = s.t_attitude = s.t_altitude = s.t_tanks = now
        fs.check(now)
        depth += rate * 0.1
        now += 100_000
    return bool(fs.latched & DEPTH_LOSS), ap


def test_depth_loss_whatever_the_planes_sign():
    """Issue 36: at 0.8 m/s, sinking 0.04 m/s too deep with the stern fins pinned nose up and the bow
    planes at 0 (the old check looked at the bow planes only); and rising too shallow with the bow
    planes full down. Each latches after time_s (15 s), not before."""
    lim = 20.0 * math.pi / 180.0
    up = 12.0 * math.pi / 180.0
    assert not _depth_loss_run(180.0, 0.04, 0.0, -lim, up, 14.0)[0]
    hit, ap = _depth_loss_run(180.0, 0.04, 0.0, -lim, up, 16.0)
    assert hit and "too deep" in ap.failsafes.events[-1][2]
    assert not _depth_loss_run(120.0, -0.05, -lim, 0.0, 0.0, 14.0)[0]
    hit, ap = _depth_loss_run(120.0, -0.05, -lim, 0.0, 0.0, 16.0)
    assert hit and "too shallow" in ap.failsafes.events[-1][2]
    assert not _depth_loss_run(120.0, -0.05, -lim, 0.0, 0.0, 16.0, rising=False)[0]   # the default
    # going toward the set point, however slowly, or with nothing at its limit: not lost
    assert not _depth_loss_run(180.0, -0.01, 0.0, -lim, up, 30.0)[0]
    assert not _depth_loss_run(180.0, 0.04, 0.0, -0.5 * lim, 0.0, 30.0)[0]
    assert not _depth_loss_run(120.0, 0.01, -lim, 0.0, 0.0, 30.0)[0]


def _surface_fix_ap(**nav):
    from autopilot.guidance import DEPTH, MissionItem
    ap = _ap(failsafe={"nav": {"sigma_max_m": 10.0, "action": "surface_fix", "fix_sigma_m": 5.0, **nav}})
    ap.arm(True, "test")
    assert ap.start_mission([MissionItem(1000.0, 0.0, DEPTH, 20.0), MissionItem(2000.0, 0.0, DEPTH, 20.0)])
    ap.nav.P[0] = ap.nav.P[2] = 60.0          # sigma_h 11 m: beyond the 10 m limit
    return ap


def _check(ap, now):
    s = ap.sensors
    s.t_rx = s.t_depth = s.t_attitude = s.t_altitude = s.t_tanks = now
    ap.now_us = now
    ap.failsafes.check(now)


def test_the_navigation_failsafe_surfaces_for_a_fix_and_resumes_the_mission():
    from autopilot import modes as M
    from autopilot.failsafe import NAV
    ap = _surface_fix_ap()
    fs, s = ap.failsafes, ap.sensors
    s.depth = 20.0
    now = 0
    while not fs.latched & NAV and now < 5_000_000:
        _check(ap, now)
        now += 100_000
    # after the debounce (1 s) it latches and surfaces, not as an emergency: the VBS keeps its water
    assert fs.latched & NAV and 1_000_000 <= now <= 1_200_000
    assert ap.mode.number == M.SURFACE and not ap.vbs.blow and fs.fixing
    ap.surface_mode.surfaced = True            # the surface mode saw its done depth
    _check(ap, now)
    ap.nav.take_fix(0.0, 0.0, 2.5, 0, 1, now)  # a GPS fix: sigma_h 11 -> 3.5 m
    assert ap.nav.sigma_h < 5.0
    _check(ap, now + 100_000)
    assert not fs.latched & NAV and fs.nav_recoveries == 1      # recovered: it may trip again
    assert ap.mode.number == M.MISSION and ap.waypoints.index == 0   # resumed at the item it left
    assert [e[1] for e in fs.events] == ["nav"]                 # the event stays in the record


def test_the_navigation_failsafe_ends_the_mission_without_a_good_fix():
    from autopilot import modes as M
    ap = _surface_fix_ap(fix_timeout_s=60.0)
    fs = ap.failsafes
    now = 0
    while ap.mode.number != M.SURFACE:
        _check(ap, now)
        now += 100_000
    ap.surface_mode.surfaced = True
    t_surf = now
    while fs.fixing and now < t_surf + 120_000_000:
        _check(ap, now)
        now += 100_000
    assert not fs.fixing and 60_000_000 <= now - t_surf <= 60_300_000
    assert ap.mode.number == M.SURFACE and fs.nav_recoveries == 0      # stays surfaced, still latched
    assert any("no good fix" in n for _, n in ap.notes)


def test_the_navigation_failsafe_only_watches_missions():
    from autopilot.failsafe import NAV
    ap = _ap(failsafe={"nav": {"sigma_max_m": 10.0, "action": "surface_fix"}})
    ap.arm(True, "test")
    ap.hold_depth(20.0)
    ap.nav.P[0] = ap.nav.P[2] = 60.0
    for k in range(50):
        _check(ap, k * 100_000)
    assert not ap.failsafes.latched & NAV     # depth hold does not steer by the position


def _runaway_run(water_m3: float, depth0: float, rate: float, seconds: float, trim_est: float = 0.0, **over):
    """Hold 150 m with both tanks at ``water_m3`` and the vehicle moving ``rate`` (m/s down) from
    ``depth0``; the failsafe task every 0.1 s for ``seconds``."""
    ap = _ap(vbs={"strategy": "coupled"}, **over)
    fs, s, t = ap.failsafes, ap.sensors, ap.targets
    ap.hold_depth(150.0)
    t.use_depth, t.planes_enabled, t.depth = True, True, 150.0
    ap.vbs.trim_est = trim_est
    s.u = 0.4
    depth, now = depth0, 0
    for i in range(2):
        s.tank_water[i] = water_m3
    while now < int(seconds * 1e6):
        s.depth, s.z_rate = depth, rate
        s.t_rx = s.t_depth = s.t_attitude = s.t_altitude = s.t_tanks = now
        ap.now_us = now
        fs.check(now)
        depth += rate * 0.1
        now += 100_000
    return ap


def test_the_vbs_runaway_light_and_rising():
    from autopilot.failsafe import VBS_RUNAWAY
    ref = _ap().vbs.tanks[0].ref_water_m3
    light = ref - 0.020                              # 20 L out of each tank: ~20 kg a tank light
    ap = _runaway_run(light, 135.0, -0.1, 29.0)      # 15 m too shallow and rising: 29 s, not yet
    assert not ap.failsafes.latched & VBS_RUNAWAY
    ap = _runaway_run(light, 135.0, -0.1, 31.0)
    assert ap.failsafes.latched & VBS_RUNAWAY and ap.vbs.neutral and not ap.vbs.blow
    assert ap.mode is not ap.surface_mode            # vbs_neutral: the planes fly on
    ev = ap.failsafes.status()[-1]
    assert ev["name"] == "vbs_runaway" and ev["action"] == "vbs_neutral" and "light" in ev["reason"]


def test_no_vbs_runaway_when_the_ballast_is_right_or_the_vehicle_closing():
    from autopilot.failsafe import VBS_RUNAWAY
    ref = _ap().vbs.tanks[0].ref_water_m3
    # light and too shallow, but coming down toward the set point
    assert not _runaway_run(ref - 0.020, 135.0, +0.05, 60.0).failsafes.latched & VBS_RUNAWAY
    # light and rising, too deep: the tanks lift a heavy vehicle toward its set point
    assert not _runaway_run(ref - 0.020, 170.0, -0.1, 60.0).failsafes.latched & VBS_RUNAWAY
    # 20 kg a tank out, but the neutral ballast is -15 kg a tank (a payload taken on): 5 kg from it
    assert not _runaway_run(ref - 0.020, 135.0, -0.1, 60.0, trim_est=-15.0).failsafes.latched & VBS_RUNAWAY
    # heavy and sinking too deep: a runaway too
    ap = _runaway_run(ref + 0.020, 165.0, +0.1, 31.0)
    assert ap.failsafes.latched & VBS_RUNAWAY and "heavy" in ap.failsafes.status()[-1]["reason"]


def test_vbs_neutral_drives_both_tanks_to_the_neutral_ballast():
    ap = _runaway_run(_ap().vbs.tanks[0].ref_water_m3 - 0.020, 135.0, -0.1, 31.0, trim_est=2.5)
    v, s = ap.vbs, ap.sensors
    v.carry_i = v.m_carry = 5.0
    v.step(s, 150.0, 0.0, True, -0.3, 0.0, 0.1)      # the bow planes full down: the law would go light
    assert v.mass_set[0] == v.mass_set[1] == 2.5 and v.m_carry == 0.0
    assert v.tanks[0].pump_dir > 0 or v.tanks[0].ff_open > 0.0    # filling toward +2.5 kg from -20


def test_the_heartbeat_names_the_first_failsafe():
    from autopilot.failsafe import NAMES, PLANT, VBS_RUNAWAY, first_failsafe
    assert first_failsafe(0) == 0 and first_failsafe(PLANT) == 1
    assert first_failsafe(VBS_RUNAWAY) == 17 and first_failsafe(VBS_RUNAWAY | 1 << 12) == 13
    assert len(NAMES) == 17 and max(NAMES) < 1 << 32     # AP_EMERGENCY.failsafe is 32 bits
