"""Chapter 3 in closed loop over the bus contract, in one process (in-memory link and python-can's
virtual bus) and between two processes over the software bus.

Each set point is applied one step after the start, as `python -m autopilot run` applies its
command-line mode after the first exchange, so in-process and two-process runs are the same run.
"""

import math

import numpy as np
import pytest

import configs
from autopilot.guidance import DEPTH, MissionItem, lawnmower
from sil.lockstep import COLUMNS, InProcessLoop, settle_time

pytestmark = pytest.mark.slow      # closed-loop simulations: pytest -m "not slow" leaves them out

DEG = math.pi / 180.0
DT = 0.02


# Chapter 3 is the thesis' controller: its fixed gains and its altitude keeping (pitch set point 0,
# the altimeter alone). The envelope's additions are tested where they are named (AUTOPILOT_NOW).
THESIS = {"gain_schedule": {"enabled": False}, "terrain": {"guidance": False}, "speed_assist": {"enabled": False}}
AUTOPILOT_NOW = {}


def start(depth, u, transport="local", ap=None, **extra):
    ov = {"plant": {"initial": {"position_ned": [0.0, 0.0, depth], "body_velocity": [u, 0.0, 0.0],
                                "thrust": 31.4 * u * u}},
          "sensors": configs.perfect_overrides("sensors")}           # the thesis' perfect sensors
    ov = configs.deep_merge(ov, extra)
    return InProcessLoop(plant_overrides=ov, transport=transport, ap_overrides=THESIS if ap is None else ap or None)


def first_time(t, mask):
    idx = np.where(mask)[0]
    return float(t[idx[0]]) if len(idx) else math.inf


@pytest.fixture(scope="module")
def speed_step():
    loop = start(50.0, 0.0)
    loop.at(DT, lambda lp: lp.ap.manual(0.0, 0.0, 0.0))
    loop.at(20.0, lambda lp: lp.ap.manual(2.0, 0.0, 0.0))
    return loop.run(80.0)


def test_fig_3_4_speed_step(speed_step):
    """0 to 2 m/s 'in about 20 s without overshoot' (PI 1000/200, lag 10/(s+10), 0..400 N)."""
    t, u = speed_step.col("t"), speed_step.col("u")
    t95 = first_time(t, u >= 1.9) - 20.0
    assert t95 <= 20.0
    # The PI's zero gives this plant (2480 kg with water and surge added mass) a 1.5 % overshoot;
    # the thesis reports none. Bound at 2 %.
    assert u.max() <= 2.04
    assert abs(u[-1] - 2.0) < 0.01


@pytest.fixture(scope="module")
def depth_step():
    loop = start(1.0, 2.0)
    loop.at(DT, lambda lp: lp.ap.hold_depth(1.0, 0.0, 2.0))
    loop.at(30.0, lambda lp: lp.ap.hold_depth(21.0, 0.0, 2.0))
    return loop.run(200.0)


def test_fig_3_8_depth_step(depth_step):
    """20 m deeper on the bow planes at 2 m/s 'within 60 s' (PID 4/0.05/4, planes +-20 deg, 1 deg/s)."""
    t, z = depth_step.col("t"), depth_step.col("depth")
    assert first_time(t, z >= 21.0) - 30.0 <= 60.0
    # the 1 deg/s fins overshoot (measured 4.9 m) and it settles within 1 m by 90 s after the step
    assert z.max() < 27.0
    assert settle_time(t, z, 21.0, 1.0, 30.0) - 30.0 <= 100.0
    assert abs(z[-1] - 21.0) < 0.3
    assert np.abs(depth_step.col("pitch")).max() < 8 * DEG          # pitch held near level meanwhile


@pytest.fixture(scope="module")
def pitch_step():
    loop = start(50.0, 2.0)
    loop.at(DT, lambda lp: lp.ap.manual(2.0, 0.0, 0.0))
    loop.at(30.0, lambda lp: lp.ap.manual(2.0, 10 * DEG, 0.0))
    return loop.run(120.0)


def test_fig_3_14_pitch_step(pitch_step):
    """0 to 10 deg on the stern planes 'within 20 s' (PID 1.5/0.05/4)."""
    t, th = pitch_step.col("t"), pitch_step.col("pitch") / DEG
    assert settle_time(t, th, 10.0, 0.5, 30.0) - 30.0 <= 20.0
    assert th.max() < 10.6


@pytest.fixture(scope="module")
def heading_step():
    loop = start(50.0, 2.0)
    loop.at(DT, lambda lp: lp.ap.manual(2.0, 0.0, 0.0))
    loop.at(30.0, lambda lp: lp.ap.manual(2.0, 0.0, 10 * DEG))
    return loop.run(120.0)


def test_fig_3_15_heading_step(heading_step):
    """0 to 10 deg heading with the X mixing of Eqs. 3.3-3.4 'within 20 s' (PID 3/0.1/3)."""
    t, psi = heading_step.col("t"), heading_step.col("yaw") / DEG
    assert first_time(t, psi >= 9.5) - 30.0 <= 20.0
    # 1 deg/s fins and the integrator overshoot to 13.3 deg (thesis: none); settles within
    # 0.5 deg by 40 s after the step
    assert psi.max() < 14.0
    assert settle_time(t, psi, 10.0, 0.5, 30.0) - 30.0 <= 45.0
    # heading on the stern planes alone: the bow planes stay neutral, pitch stays level
    assert np.abs(heading_step.col("fin0")).max() == 0.0
    assert np.abs(heading_step.col("pitch")).max() < 1.5 * DEG


def dive(speed, duration):
    loop = start(1.0, speed, environment={"seabed": {"azimuth_deg": 0.0,
                                                     "components": [{"type": "flat", "depth": 3000.0}]}})
    loop.at(DT, lambda lp: lp.ap.hold_depth(1.0, 0.0, speed))
    loop.at(30.0, lambda lp: lp.ap.hold_depth(1001.0, 0.0, speed))
    return loop, loop.run(duration)


def test_fig_3_16_large_depth_change_at_2_m_s():
    """1000 m dive pointing at the depth (45 deg, bow planes neutral beyond 50 m of error)."""
    loop, r = dive(2.0, 1150.0)
    t, z = r.col("t"), r.col("depth")
    assert first_time(t, z >= 1000.0) - 30.0 < 1100.0
    assert r.col("pitch").min() == pytest.approx(-45 * DEG, abs=1.0 * DEG)
    big = (t > 60) & (t < 700)
    assert np.abs(r.col("fin0")[big]).max() < 1e-9            # bow planes neutral meanwhile
    assert settle_time(t, z, 1001.0, 1.5, 30.0) < 1150.0


def test_fig_3_16_at_1_5_m_s_is_limited_by_plane_authority():
    """At the thesis' 1.5 m/s our stern planes cannot hold 45 deg: with the NACA 0021 stand-in,
    cl(20 deg) = 0.99 gives 4 x 0.707 x 0.5 rho u^2 S cl x 3.2 m = 1.40 kNm of pitch moment, and
    the CoG 0.0925 m below the CoB restores 2260 kg g 0.0925 sin 45 = 1.45 kNm. The dive settles
    near -42 deg with the planes saturated and takes ~1800 s instead of < 1100 s (docs/model.md)."""
    loop, r = dive(1.5, 2000.0)
    t, z = r.col("t"), r.col("depth")
    theta_min = r.col("pitch").min() / DEG
    assert -44.0 < theta_min < -40.0
    mid = (t > 400) & (t < 1200)
    assert np.all(np.abs(np.abs(r.col("fin2")[mid]) - 20 * DEG) < 0.01 * DEG)   # stern planes saturated
    reach = first_time(t, z >= 1000.0) - 30.0
    assert 1500.0 < reach < 2000.0


def test_fig_3_21_lawnmower_enters_every_hit_zone():
    """Lawnmower at 2 m/s; r0 = 2 L = 14.8 m. Legs 600 m, 400 m apart: the turning circle of this
    vehicle with 20 deg of stern plane at 2 m/s is ~360 m across (no Munk moment, see docs/model.md)."""
    # the thesis' waypoint acceptance (its radii only, no fly-by turns: each waypoint flown to)
    loop = start(20.0, 2.0, ap={**THESIS, "waypoints": {"sequencing": "radius"}})
    items = lawnmower(100.0, 0.0, 0.0, 600.0, 400.0, 4, DEPTH, 20.0)
    loop.at(DT, lambda lp: lp.ap.start_mission(items, end="depth_hold"))     # the thesis' end: hold depth
    r = loop.run(3000.0)
    n, e = r.col("north"), r.col("east")
    for i, w in enumerate(items):
        assert np.hypot(n - w.north, e - w.east).min() <= 14.8, f"waypoint {i} missed"
    ev = loop.ap.waypoints.events()
    assert [x[0] for x in ev] == list(range(len(items))) and all(x[1] == 0 for x in ev)   # all by 'hit'
    assert [i for _, i in loop.ap.items_reached] == list(range(len(items)))
    assert loop.ap.mode.name == "depth" and loop.ap.mode_log[-1][3] == "mission complete"
    assert np.abs(r.col("depth")[r.col("t") > 100] - 20.0).max() < 1.0


SINUSOID = {"azimuth_deg": 0.0, "components": [{"type": "flat", "depth": 100.0},
                                                 {"type": "sinusoid", "amplitude": 2.0, "wavelength": 75.0,
                                                  "phase_deg": 0.0}]}


def test_altitude_keeping_over_sinusoid():
    """10 m over the 2 m / 75 m sinusoid at 1.5 m/s. The seabed's 50 s period needs ~1.1 deg/s of
    bow plane at the amplitudes involved, just above the 1 deg/s limit, so the vehicle follows it
    with a lag: measured RMS altitude error 1.53 m, max 2.19 m (bounds below leave ~5 % margin)."""
    loop = start(90.0, 1.5, environment={"seabed": SINUSOID})
    loop.at(DT, lambda lp: lp.ap.hold_altitude(10.0, 0.0, 1.5))
    r = loop.run(600.0)
    t = r.col("t")
    alt = (r.col("seabed") - r.col("depth"))[t > 100]
    rms = float(np.sqrt(np.mean((alt - 10.0) ** 2)))
    print(f"altitude keeping: RMS error {rms:.3f} m, max {np.abs(alt - 10.0).max():.3f} m")
    assert rms < 1.6 and np.abs(alt - 10.0).max() < 2.3
    assert abs(alt.mean() - 10.0) < 0.3
    assert alt.min() > 3.0                      # never below the altitude floor


def test_altimeter_dropout_holds_depth():
    """The mode's own answer to a dropout. The altimeter failsafe (10 s, then surface; its own
    scenario failsafe_altimeter) is given 10 minutes here so that the mode's holding shows."""
    import configs

    loop = start(90.0, 1.5, environment={"seabed": SINUSOID})
    ap = loop.ap
    ap.configure(configs.validate("autopilot", configs.deep_merge(ap.cfg, {"failsafe": {"altimeter_timeout_s": 600.0}}),
                                  "test"))
    loop.at(DT, lambda lp: lp.ap.hold_altitude(10.0, 0.0, 1.5))

    def drop(lp):
        lp.plant.sensors.max_range = 1.0      # the altimeter sees nothing from now on

    loop.at(100.0, drop)
    r = loop.run(200.0)
    t, z = r.col("t"), r.col("depth")
    held = z[t > 150]
    assert np.ptp(held) < 0.5                              # holds the last depth set point
    assert any("altimeter lost" in n for _, n in loop.ap.notes)
    assert loop.ap.mode.name == "altitude"                  # configured action: hold_depth


def test_virtual_bus_matches_in_memory_link():
    runs = []
    for transport in ("local", "virtual:closedloop"):
        loop = start(5.0, 2.0, transport=transport)
        loop.at(DT, lambda lp: lp.ap.hold_depth(25.0, 10 * DEG, 2.0))
        runs.append(loop.run(30.0).data)
        loop.close()
    assert np.array_equal(runs[0], runs[1], equal_nan=True)     # nav columns: NaN before the first AP_NAV


@pytest.mark.parametrize("via", ["broker", "pair"])
def test_two_processes_match_one_process(tmp_path, software_bus, via):
    """Lockstep: plant and autopilot as separate processes over the software bus (its broker, or a
    pair of their own with no broker: what sil run flies on) give the identical trajectory (bit
    for bit) to the in-process run of the same manoeuvre."""
    from sil.procs import run_two_process

    ov = {"plant": {"initial": {"position_ned": [0.0, 0.0, 5.0], "body_velocity": [2.0, 0.0, 0.0],
                                "thrust": 125.6}},
          "sensors": configs.perfect_overrides("sensors")}      # as start() gives the one-process run
    csv = tmp_path / "two.csv"
    log = tmp_path / "bus.asc"
    bus = software_bus.get("unix", software_bus["auvbus"]) if via == "broker" else None
    summary = run_two_process(60.0, bus=bus, plant_overrides=ov,
                              autopilot_args=["--mode", "depth", "--depth", "25", "--heading-deg", "10",
                                              "--speed", "2.0"], record=str(csv), log=str(log))
    assert summary["plant_status"] == 0 and summary["autopilot_status"] == 0 and summary["steps"] == 3000
    two = np.loadtxt(csv, delimiter=",", skiprows=1)
    loop = start(5.0, 2.0, ap=AUTOPILOT_NOW)        # the autopilot process runs the shipped config
    loop.at(DT, lambda lp: lp.ap.hold_depth(25.0, 10 * DEG, 2.0))
    one = loop.run(60.0).data
    cols = [i for i, c in enumerate(COLUMNS) if c != "mode"]   # the plant process does not know the mode
    assert two.shape == one.shape
    # the navigation columns are NaN until the autopilot's first AP_NAV (in both)
    assert np.array_equal(two[:, cols], one[:, cols], equal_nan=True)
    # the bus log reads back with python-can and decodes with cantools
    import can
    import cantools

    from configs.wire import DBC_PATH

    db = cantools.database.load_file(str(DBC_PATH))
    frames = list(can.LogReader(str(log)))
    assert len(frames) > 3000 * 8
    names = {db.get_message_by_frame_id(f.arbitration_id).name for f in frames}
    assert {"PLANT_TIME", "AP_SYNC", "ACT_PLANES_1", "NAV_DEPTH"} <= names
    last_time = [f for f in frames if f.arbitration_id == 0x080][-1]
    assert db.decode_message(0x080, last_time.data)["step"] == 3000


def test_altitude_floor_climbs():
    """A seabed that rises 12 m in 30 m (a cliff) under a 10 m altitude set point: the vehicle
    climbs as soon as it is below the 3 m floor, and the event is noted."""
    bed = {"azimuth_deg": 0.0, "components": [{"type": "piecewise", "points": [[0.0, 100.0], [150.0, 100.0],
                                                                              [180.0, 88.0], [1000.0, 88.0]]}]}
    loop = start(90.0, 1.5, environment={"seabed": bed})
    loop.at(DT, lambda lp: lp.ap.hold_altitude(10.0, 0.0, 1.5))
    r = loop.run(200.0)
    alt = r.col("seabed") - r.col("depth")
    assert 0.5 < alt.min() < 3.0            # went below the floor (measured 1.99 m), never touched
    assert any("below altitude floor" in n for _, n in loop.ap.notes)
    assert loop.ap.altitude_mode.floor_events == 1
    assert abs(alt[-1] - 10.0) < 0.5


def test_terrain_guidance_climbs_before_the_cliff():
    """The same cliff with terrain guidance: the forward sounder sees it, the vehicle climbs early
    and never goes below the floor, and the climb is over by the top."""
    bed = {"azimuth_deg": 0.0, "components": [{"type": "piecewise", "points": [[0.0, 100.0], [150.0, 100.0],
                                                                              [180.0, 88.0], [1000.0, 88.0]]}]}
    loop = start(90.0, 1.5, ap=AUTOPILOT_NOW, environment={"seabed": bed})
    loop.at(DT, lambda lp: lp.ap.hold_altitude(10.0, 0.0, 1.5))
    r = loop.run(200.0)
    alt = r.col("seabed") - r.col("depth")
    assert alt.min() > loop.ap.altitude_mode.floor           # measured 8.1 m
    assert loop.ap.altitude_mode.floor_events == 0
    assert loop.plant.seabed_contact_us == 0
    assert abs(alt[-1] - 10.0) < 0.5


def test_descent_carrot_under_guidance_and_not_after_it():
    """Under guidance a set point far below the vehicle is seen as a carrot by the depth loop (its
    integrator held); a depth hold entered from there sees its own set point, not a stale carrot."""
    bed = {"azimuth_deg": 0.0, "components": [{"type": "flat", "depth": 300.0}]}
    loop = start(250.0, 1.5, ap=AUTOPILOT_NOW, environment={"seabed": bed})
    loop.at(DT, lambda lp: lp.ap.hold_altitude(10.0, 0.0, 1.5))
    seen = {}

    def under_guidance(lp):
        t = lp.ap.targets
        seen["guided"] = (t.carrot, t.depth - lp.ap.sensors.depth, lp.ap.altitude_mode.depth_set)

    loop.at(5.0, under_guidance)
    loop.at(5.1, lambda lp: lp.ap.hold_depth(260.0, 0.0, 1.5))

    def depth_hold(lp):
        seen["depth"] = (lp.ap.targets.carrot, lp.ap.targets.depth)

    loop.at(6.0, depth_hold)
    loop.run(6.5)
    carrot, lead, mode_set = seen["guided"]
    # 40 m above its set point: the loop sees at most half a full plane of P (2.5 m at 1.5 m/s)
    assert carrot and 0.0 < lead < 3.0 and mode_set - 250.0 > 10.0
    assert seen["depth"] == (False, 260.0)


def test_altimeter_lost_the_dvl_beams_keep_altitude():
    """With terrain guidance the DVL's beams give the altitude when the altimeter is lost."""
    loop = start(90.0, 1.5, ap=AUTOPILOT_NOW, environment={"seabed": SINUSOID})
    loop.at(DT, lambda lp: lp.ap.hold_altitude(10.0, 0.0, 1.5))

    def drop(lp):
        lp.plant.sensors.max_range = 1.0      # the altimeter sees nothing from now on

    loop.at(100.0, drop)
    r = loop.run(250.0)
    t = r.col("t")
    alt = (r.col("seabed") - r.col("depth"))[t > 150]
    assert np.abs(alt - 10.0).max() < 2.0                   # still following the seabed
    assert any("altitude from the DVL" in n for _, n in loop.ap.notes)
    assert not loop.ap.failsafes.latched


def test_mode_changes_are_recorded_with_reasons():
    loop = start(20.0, 1.5)
    loop.at(DT, lambda lp: lp.ap.hold_depth(20.0, 0.0, 1.5, reason="operator"))
    loop.at(5.0, lambda lp: lp.ap.set_mode(4, "test surface"))
    loop.at(6.0, lambda lp: lp.ap.set_mode(3, "no mission"))      # refused: nothing loaded
    loop.run(10.0)
    log = [(a, b, why) for _, a, b, why in loop.ap.mode_log]
    assert log == [("idle", "depth", "operator"), ("depth", "surface", "test surface")]
    assert any("cannot enter mission" in n for _, n in loop.ap.notes)


@pytest.mark.parametrize("ext", [".blf", ".log"])
def test_bus_log_formats(tmp_path, ext):
    import can

    from configs.wire import LocalLink, LoggingPort

    link = LocalLink()
    t = {"now": 0.0}
    port = LoggingPort(link.a, str(tmp_path / f"bus{ext}"), lambda: t["now"])
    for k in range(10):
        t["now"] = k * 0.02
        port.send(0x101, bytes([k] * 8))
        port.flush()
    port.close()
    frames = list(can.LogReader(str(tmp_path / f"bus{ext}")))
    assert [f.data[0] for f in frames] == list(range(10))
    assert frames[-1].timestamp == pytest.approx(0.18, abs=1e-5)


def test_real_time_processes(software_bus):
    """Both processes pace themselves on the wall clock for 3 s; commands still flow."""
    import json
    import sys

    from sil.procs import ProcessGroup

    bus = software_bus.get("unix", software_bus["auvbus"])
    with ProcessGroup() as g:
        # the autopilot stops first: outliving the plant would (rightly) be its plant failsafe
        ap = g.start("ap", [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--realtime", "--duration", "2.5",
                            "--mode", "depth", "--depth", "12", "--speed", "1.0", "--status-json",
                            str(g.log_dir / "ap.json"), "--gcs", "none"])
        plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--realtime",
                                  "--duration", "3"])
        assert plant.wait(30) == 0, plant.tail()
        assert ap.wait(30) == 0, ap.tail()
        summary = plant.stdout_json()
        st = json.loads((g.log_dir / "ap.json").read_text())
    assert summary["steps"] == 150 and summary["rx_frames"] > 100
    assert st["mode"] == "depth" and st["frames"] > 500
    assert st["lateness"]["ticks"] > 100 and st["failsafes"] == []


def test_a_wall_too_tall_to_climb_stops_the_vehicle_short_of_it():
    """A 60 m wall 60 m ahead at 2 m/s and 10 m altitude: its top is not seen, the vehicle slows,
    then stops and climbs on the VBS; each decision is a note (a STATUSTEXT on the ground link);
    the hull never touches."""
    bed = {"azimuth_deg": 0.0, "components": [{"type": "piecewise", "points": [[0.0, 100.0], [60.0, 100.0],
                                                                              [61.0, 40.0], [1000.0, 40.0]]}]}
    loop = start(90.0, 2.0, ap=AUTOPILOT_NOW, environment={"seabed": bed})
    loop.at(DT, lambda lp: lp.ap.hold_altitude(10.0, 0.0, 2.0))
    loop.run(120.0)
    notes = [n for _, n in loop.ap.notes]
    assert any(n.startswith("terrain ahead steeper than the vehicle can follow (a wall") for n in notes), notes
    assert any(n.startswith("terrain ahead cannot be cleared") and n.endswith("stop and climb") for n in notes)
    assert loop.plant.seabed_contact_us == 0 and loop.plant.seabed_clearance_min > 3.0
    assert loop.ap.vbs.blow and loop.ap.mode is loop.ap.surface_mode


def test_a_light_vehicle_too_slow_to_descend_speeds_up():
    """speed_assist (descending): at 0.8 m/s the 57 N light vehicle cannot dive on its planes (their force goes
    with u^2): over a -10 deg slope it rose with its planes full down and its nose 9 deg down, to
    100 m above the seabed. Too shallow by 3 m and not closing for 10 s, it speeds up to 1.2 m/s,
    follows the slope down and goes back to 0.8 m/s once there (no VBS: the planes alone)."""
    bed = {"azimuth_deg": 0.0, "components": [{"type": "flat", "depth": 300.0},
                                              {"type": "incline", "slope_deg": -10.0, "start": 150.0, "end": 350.0}]}
    loop = InProcessLoop(plant_overrides={"plant": {"initial": {"position_ned": [0.0, 0.0, 292.0],
                                                                "body_velocity": [0.8, 0.0, 0.0], "thrust": 20.0}},
                                          "environment": {"seabed": bed}})
    loop.at(DT, lambda lp: lp.ap.hold_altitude(8.0, 0.0, 0.8))
    r = loop.run(600.0)
    notes = [n for _, n in loop.ap.notes]
    assert any(n.startswith("cannot descend at 0.8 m/s") and "speeding up to 1.2 m/s" in n for n in notes), notes
    assert "descended: back to 0.8 m/s" in notes
    t, alt = r.col("t"), r.col("seabed") - r.col("depth")
    assert alt.min() > 3.0                             # never below the floor on the way down
    # it was 100 m above the seabed; now it peaks about 8 m high (16.2 m measured): the speed-up
    # waits for 3 m of error not closing for 10 s, and 1.2 m/s dives at 15 deg onto a 10 deg slope
    assert alt[t > 100.0].max() < 20.0, alt.max()
    assert abs(r.col("u")[-1] - 0.8) < 0.05            # and back at its set speed


def test_a_vehicle_too_heavy_for_its_planes_speeds_up_before_it_sinks():
    """speed_assist (climbing): 56 kg (the VBS's whole capacity) taken on at 0.14 kg/s with the VBS
    off. At 1.5 m/s the planes alone cannot carry it: without the assist, this run sank to 0.33 m
    over the seabed (the min-altitude failsafe); sped up only once the planes were pinned, the
    vehicle could not accelerate (a heavy vehicle flies at a high angle of attack). With the bow
    planes at 80 % for 3 s it speeds up to 2.0 m/s, where the planes hold it, and stays there while
    the mass is aboard."""
    bed = {"azimuth_deg": 0.0, "components": [{"type": "flat", "depth": 300.0}]}
    loop = InProcessLoop(plant_overrides={"plant": {"initial": {"position_ned": [0.0, 0.0, 290.0],
                                                                "body_velocity": [1.5, 0.0, 0.0], "thrust": 70.6}},
                                          "environment": {"seabed": bed}})
    loop.at(DT, lambda lp: lp.ap.hold_altitude(10.0, 0.0, 1.5))

    def take_on(lp):
        lp.plant.payload_rate[lp.plant.payload_names.index("cable")] = 0.14

    def stop(lp):
        lp.plant.payload_rate[lp.plant.payload_names.index("cable")] = 0.0

    loop.at(50.0, take_on)
    loop.at(450.0, stop)
    r = loop.run(600.0)
    notes = [n for _, n in loop.ap.notes]
    assert any(n.startswith("the planes alone will not hold the vehicle at 1.5 m/s") for n in notes), notes
    alt = r.col("seabed") - r.col("depth")
    assert alt.min() > 5.0, alt.min()                  # it was on the seabed; measured 7.4 m
    assert not loop.ap.failsafes.latched
    assert abs(r.col("u")[-1] - 2.0) < 0.05            # 56 kg still aboard: it keeps the speed
    assert not any(n.startswith("the planes hold the vehicle again") for n in notes)


@pytest.mark.parametrize("end", ["surface", "loiter", "depth_hold"])
def test_a_mission_ends_with_its_end_action(end):
    """issue 37: after the last item the vehicle drove on in depth hold (5 km in one case). The end
    action: surface (the default), loiter round the last item at its depth, or the old depth hold."""
    loop = start(20.0, 1.5, ap={"mission_end": {"action": end}})
    items = [MissionItem(200.0, 0.0, DEPTH, 25.0)]
    loop.at(DT, lambda lp: lp.ap.start_mission(items))
    r = loop.run(900.0)
    ap = loop.ap
    assert ap.waypoints.done and [i for _, i in ap.items_reached] == [0]
    n, e, d = r.col("north"), r.col("east"), r.col("depth")
    late = r.col("t") > 600.0
    if end == "surface":
        assert ap.mode.name == "surface" and ap.mode_log[-1][3] == "mission complete: surfacing"
        assert d[-1] < 2.0
    elif end == "loiter":
        assert ap.mode.name == "mission" and ap.mission_mode.loitering
        rho = np.hypot(n[late] - 200.0, e[late])
        r_l = 50.0 * 7.4
        # the circle flown within a quarter of its radius (no current; the plant skids in its turns)
        assert np.abs(rho - r_l).max() < 0.25 * r_l
        assert np.abs(d[late] - 25.0).max() < 1.0
    else:
        assert ap.mode.name == "depth" and ap.mode_log[-1][3] == "mission complete"
        assert np.hypot(n[-1] - 200.0, e[-1]) > 500.0        # ... and drives on
