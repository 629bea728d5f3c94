"""The SIL metrics on made-up time series whose answers are known: tracking up to the first
failsafe and over the whole run, speed, thrust and VBS-limit times, per-item mission figures,
checks on text metrics, and checks on unknown metrics refused before a run."""

import math

import numpy as np
import pytest

import configs
from autopilot.core import load_config
from plant_sim.record import COLUMNS
from sil.metrics import check_names, evaluate, metrics

DT = 0.1
AP = load_config()


def series(seconds=300.0, **cols):
    """A run of ``seconds`` at DT: level at 20 m over a flat 100 m bottom at 1.5 m/s with 50 N of
    thrust and the tanks at their reference fill, unless ``cols`` says otherwise (name -> array or
    function of t)."""
    t = np.arange(0.0, seconds + DT / 2, DT)
    d = np.zeros((len(t), len(COLUMNS)))
    base = {"t": t, "depth": 20.0, "seabed": 100.0, "u": 1.5, "thrust": 50.0,
            "water_fore": AP["vbs"]["reference_water_l"][0], "water_aft": AP["vbs"]["reference_water_l"][1]}
    base.update(cols)
    for name, v in base.items():
        d[:, COLUMNS.index(name)] = v(t) if callable(v) else v
    return d


def scenario(**kw):
    sc = {"name": "m", "description": "", "duration_s": 300.0, "command": {"mode": "depth", "depth": 20.0,
                                                                          "speed": 1.5},
          "events": [], "checks": [], "mission": [], "mission_tolerance_m": 2.0}
    sc.update(kw)
    return sc


def status(failsafes=(), reached=(), mode="depth"):
    return {"mode": mode, "tasks": [], "failsafes": [{"name": n, "t_s": ts} for n, ts in failsafes],
            "items_reached": [[int(ts * 1e6), i] for ts, i in reached]}


def test_tracking_stops_at_the_first_failsafe_and_the_whole_run_is_beside_it():
    # on depth to 200 s, then (the failsafe surfacing it) 20 m off
    d = series(depth=lambda t: np.where(t < 200.0, 20.0, 0.0))
    m = metrics(d, scenario(), {}, status([("leak", 200.0)]), AP)
    assert m["depth_rms_m"] == 0.0 and m["depth_max_err_m"] == 0.0
    assert m["depth_max_err_whole_m"] == 20.0
    # errors are taken from min(60 s, a tenth of the run) = 30 s: 100 s of 270 s at 20 m of error
    assert m["depth_rms_whole_m"] == pytest.approx(20.0 * math.sqrt(1001 / 2701), rel=1e-9)
    assert m["failsafe_first"] == "leak" and m["failsafe_first_s"] == 200.0
    assert metrics(d, scenario(), {}, status(), AP)["failsafe_first"] == "none"


def test_speed_thrust_and_vbs_limit_times():
    lim = AP["vbs"]["mass_limit_kg"]
    full = AP["vbs"]["reference_water_l"][1] + lim / AP["vbs"]["water_density"] * 1e3   # +28 kg of water
    d = series(u=lambda t: np.where(t < 150.0, 1.5, 1.8),                   # 0.3 m/s fast from 150 s
               thrust=lambda t: np.where(t < 150.0, 50.0, 0.0),             # coasting with no thrust
               water_aft=lambda t: np.where(t < 250.0, 30.0, full))         # aft tank at +28 kg from 250 s
    m = metrics(d, scenario(), {}, status(), AP)
    assert m["speed_max_err_mps"] == pytest.approx(0.3)
    assert m["speed_mean_err_mps"] == pytest.approx(0.3 * 1500 / 2701, rel=0.01)     # from 30 s on
    assert m["thrust_zero_s"] == pytest.approx(150.0, abs=1.5 * DT)   # +- a sample: both ends count
    assert m["vbs_at_limit_aft_s"] == pytest.approx(50.0, abs=1.5 * DT) and m["vbs_at_limit_fore_s"] == 0.0
    assert m["vbs_at_limit_s"] == m["vbs_at_limit_aft_s"]
    # a speed command event sets the speed error's reference from its time on
    sc = scenario(events=[{"type": "command", "t": 150.0, "mode": "depth", "depth": 20.0, "speed": 1.8}])
    m = metrics(d, sc, {}, status(), AP)
    assert m["speed_max_err_mps"] == pytest.approx(0.0, abs=1e-12)


def test_a_mission_item_is_reached_only_at_its_depth():
    """Two items: the first acquired (horizontally) at 100 s at its depth, the second acquired at
    200 s while still 5 m shallow of it (tolerance 2 m): one reached, two acquired."""
    items = [{"north": 100.0, "east": 0.0, "kind": "depth", "value": 20.0, "speed": 0.0},
             {"north": 200.0, "east": 0.0, "kind": "depth", "value": 30.0, "speed": 2.0}]
    d = series(depth=lambda t: np.where(t < 100.5, 20.0, 25.0),
               u=lambda t: np.where((t < 100.0) | (t >= 200.0), 1.5, 2.0))
    sc = scenario(command={"mode": "mission", "depth": 10.0, "speed": 1.5}, mission=items)
    m = metrics(d, sc, {}, status(reached=[(100.0, 0), (200.0, 1)]), AP)
    assert m["items_acquired"] == 2 and m["items_reached"] == 1 and m["items_total"] == 2
    assert m["item_0_reached"] == 1.0 and m["item_1_reached"] == 0.0
    assert m["item_0_acquired_s"] == 100.0 and m["item_1_err_m"] == pytest.approx(5.0)
    assert m["item_1_leg_rms_m"] == pytest.approx(5.0, rel=0.01)
    # each leg's speed is its item's (0: the cruise speed), then cruise once complete: no speed error
    # but at most the sample on each leg boundary (made-up times on a float grid)
    assert m["speed_rms_err_mps"] < 0.5 * math.sqrt(2 / 2701) + 1e-9
    # an item never acquired: not reached, and the count says so
    m = metrics(d, sc, {}, status(reached=[(100.0, 0)]), AP)
    assert m["items_reached"] == 1 and m["item_1_reached"] == 0.0 and "item_1_acquired_s" not in m


def test_checks_on_text_metrics():
    mets = {"final_mode": "altitude", "failsafe_first": "none", "depth_rms_m": 0.4}
    checks = [{"metric": "final_mode", "kind": "equals", "value": "altitude", "limit": None},
              {"metric": "failsafe_first", "kind": "in", "values": ["none", "leak"], "limit": None},
              {"metric": "final_mode", "kind": "equals", "value": "surface", "limit": None},
              {"metric": "final_mode", "kind": "max", "limit": 1.0},          # a text metric against a limit
              {"metric": "depth_rms_m", "kind": "max", "limit": 0.5},
              {"metric": "failsafe_first_s", "kind": "max", "limit": 10.0}]   # no failsafe: no such figure
    got = evaluate(checks, mets)
    assert [c["passed"] for c in got] == [True, True, False, False, True, False]
    assert got[0]["name"] == "final_mode == altitude" and got[1]["limit"] == ["none", "leak"]
    assert "no such metric" in got[5]["name"]


def test_a_check_on_an_unknown_metric_is_refused_before_the_run():
    sc = configs.validate("scenario", {**scenario(), "checks": [{"metric": "altitude_rms", "kind": "max",
                                                                 "limit": 1.0}]}, "s.yaml")
    with pytest.raises(configs.ConfigError) as e:
        check_names(sc, "s.yaml")
    assert "checks[0].metric" in str(e.value) and "did you mean altitude_rms_m" in str(e.value)
    for ok in ("task_vbs_p99_us", "energy_pump_aft_kj", "item_3_reached", "failsafe_leak_t_s", "final_mode"):
        sc["checks"] = [{"metric": ok, "kind": "max", "limit": 1.0, "value": None, "values": []}]
        check_names(sc, "s.yaml")
    sc["checks"] = [{"metric": "final_mode", "kind": "equals", "limit": None, "value": None, "values": []}]
    with pytest.raises(configs.ConfigError, match="needs a value"):
        check_names(sc, "s.yaml")


# ------------------------------------------------------------------ navigation
def test_drift_bound_is_the_sensor_errors_worst_case():
    from sil.metrics import drift_bound
    sens = {"ahrs": {"heading_bias_deg": 0.1, "magnetic_variation_deg": 0.0},
            "dvl": {"scale_factor": 0.002, "misalignment_deg": 0.05},
            "channels": {"velocity": {"noise_std": 0.0}}}
    theta = math.radians(0.15)
    assert drift_bound(sens, AP, 1000.0, 600.0) == pytest.approx((0.002 + theta * 1.002) * 1000.0)
    # a magnetic variation the autopilot takes out adds nothing; one it does not, adds
    sens["ahrs"]["magnetic_variation_deg"] = 2.0
    assert drift_bound(sens, AP, 1000.0, 600.0) > 30.0
    # white noise: three sigma of its random walk at the nav task's 50 Hz
    sens["ahrs"]["magnetic_variation_deg"] = 0.0
    sens["dvl"] = {"scale_factor": 0.0, "misalignment_deg": 0.0}
    sens["ahrs"]["heading_bias_deg"] = 0.0
    sens["channels"]["velocity"]["noise_std"] = 0.01
    assert drift_bound(sens, AP, 1000.0, 3600.0) == pytest.approx(3.0 * math.sqrt(2.0) * 0.01 * math.sqrt(72.0))


def test_navigation_error_water_track_growth_and_the_first_fix():
    # true track north at 1.5 m/s; the estimate 1 m east of it, then 0.05 m/s more east from 100 s
    # (no bottom lock 100-200 s), a GPS fix at 250 s puts it back within 0.5 m
    def est_e(t):
        e = 1.0 + 0.05 * np.clip(t - 100.0, 0.0, 150.0)
        return np.where(t >= 250.0, 0.5, e)
    d = series(north=lambda t: 1.5 * t, nav_north=lambda t: 1.5 * t, nav_east=est_e, nav_sigma=2.0,
               dvl_lock=lambda t: np.where((t >= 100.0) & (t < 200.0), 2, 1),
               gps_fixes=lambda t: np.where(t >= 250.0, 1, 0))
    m = metrics(d, scenario(), {}, status(), AP)
    assert m["nav_water_track_s"] == pytest.approx(100.0, abs=DT)
    assert m["nav_error_water_track_growth_m"] == pytest.approx(0.05 * 100.0, abs=0.01)
    assert m["nav_error_at_fix_m"] == pytest.approx(1.0 + 0.05 * 150.0, abs=0.01)
    assert m["nav_fix_settle_s"] == 0.0
    assert m["nav_error_final_m"] == pytest.approx(0.5)
    assert m["nav_drift_pct"] == pytest.approx(100.0 * 0.5 / 450.0)
    assert m["nav_drift_margin_pct"] == pytest.approx(m["nav_drift_bound_pct"] - m["nav_drift_pct"])
    t = np.arange(0.0, 300.0 + DT / 2, DT)
    late = est_e(t)[t >= 200.0]                           # the last third: 200-300 s
    assert m["nav_error_rms_late_m"] == pytest.approx(float(np.sqrt(np.mean(late ** 2))))


def test_line_keeping_counts_the_survey_lines_beyond_their_run_in():
    # a 1000 m line north then a 300 m connecting leg east; on the line the track is 3 m east of it
    # beyond 200 m, 40 m off in its first 200 m (the turn onto it)
    items = [{"north": 0.0, "east": 0.0, "kind": "depth", "value": 20.0, "speed": 0.0},
             {"north": 1000.0, "east": 0.0, "kind": "depth", "value": 20.0, "speed": 0.0},
             {"north": 1000.0, "east": 300.0, "kind": "depth", "value": 20.0, "speed": 0.0}]
    north = lambda t: np.minimum(2.0 * t, 1000.0)                       # noqa: E731
    east = lambda t: np.where(t < 100.0, 40.0, np.where(t <= 500.0, 3.0, 3.0 + 2.0 * (t - 500.0)))  # noqa: E731
    d = series(seconds=650.0, north=north, east=east, nav_north=north, nav_east=east)
    sc = scenario(command={"mode": "mission", "depth": 20.0, "speed": 1.5}, mission=items, duration_s=650.0)
    m = metrics(d, sc, {}, status(reached=((0.0, 0), (500.0, 1), (650.0, 2)), mode="mission"), AP)
    assert m["line_rms_m"] == pytest.approx(3.0) and m["line_max_m"] == pytest.approx(3.0)
    # with a shorter minimum the connecting leg counts as a line too (flown on it: 0 m off)
    m = metrics(d, dict(sc, line_min_length_m=100.0), {}, status(reached=((0.0, 0), (500.0, 1), (650.0, 2)),
                                                                  mode="mission"), AP)
    on_line, on_leg = 800.0 / (2.0 * DT), 100.0 / (2.0 * DT)        # samples beyond each run-in
    assert m["line_rms_m"] == pytest.approx(3.0 * math.sqrt(on_line / (on_line + on_leg)), rel=0.01)
