"""The navigation sensors a survey AUV has: AHRS heading error, DVL bottom lock and water track with
scale and misalignment errors, GPS at the surface only, USBL fixes over the acoustic link."""

import math
import statistics

import pytest

from configs.wire import Contract, LocalLink
from configs.wire.geo import Origin
from plant_sim.node import PlantNode

DEEP = {"seabed": {"components": [{"type": "flat", "depth": 2000.0}]}}
SHALLOW = {"seabed": {"components": [{"type": "flat", "depth": 100.0}]}}


def _at(depth: float, u: float = 1.5, **extra) -> dict:
    return {"plant": {"initial": {"position_ned": [0.0, 0.0, depth], "body_velocity": [u, 0.0, 0.0]}}, **extra}


def test_heading_bias_and_magnetic_variation(make_plant):
    p = make_plant(**_at(50.0, sensors={"ahrs": {"heading_bias_deg": 0.5, "magnetic_variation_deg": 2.0}}))
    f = p.sample_sensors()
    assert f.yaw == pytest.approx(math.radians(0.5 - 2.0), abs=1e-9)      # true heading 0


def test_dvl_bottom_lock_water_track_and_its_errors(make_plant):
    cur = {"current_ned": [0.3, 0.0, 0.0]}
    p = make_plant(**_at(90.0, environment={**SHALLOW, **cur}))
    f = p.sample_sensors()
    assert f.dvl_lock == 1                                  # 10 m over the seabed: bottom lock
    assert f.u == pytest.approx(1.5) and f.u_water == pytest.approx(1.2)   # over ground / through the water
    p = make_plant(**_at(90.0, environment={**DEEP, **cur}))
    f = p.sample_sensors()
    assert f.dvl_lock == 2                                  # 1910 m over it: water track only ...
    assert f.u == pytest.approx(1.2) == f.u_water           # ... and no velocity over ground
    err = {"dvl": {"scale_factor": 0.01, "misalignment_deg": 1.0}}
    p = make_plant(**_at(90.0, environment=SHALLOW, sensors=err))
    f = p.sample_sensors()
    a = math.radians(1.0)
    assert (f.u, f.v) == pytest.approx((1.01 * 1.5 * math.cos(a), 1.01 * 1.5 * math.sin(a)), abs=1e-9)


def test_gps_only_at_the_surface_after_its_time_to_fix(make_plant):
    sens = {"gps": {"antenna_depth_m": 1.0, "time_to_fix_s": 5.0, "noise_m": 2.0}}
    p = make_plant(**_at(0.4, u=0.0, sensors=sens))
    fixes = []
    for _ in range(int(60.0 / p.dt)):
        p.step()
        if p.frame.fix_new:
            assert p.frame.fix_source == 1 and p.frame.fix_age_us == 0
            fixes.append((p.t_us, p.frame.fix_north - p.pos[0], p.frame.fix_east - p.pos[1]))
    assert p.pos[2] < 1.0
    assert 5e6 <= fixes[0][0] <= 6e6 + p.dt_us           # the first after the time to fix
    assert 54 <= len(fixes) <= 56                           # then 1 Hz
    errs = [e for _, n, e_ in fixes for e in (n, e_)]
    assert 1.4 < statistics.pstdev(errs) < 2.6              # 110 draws of sigma 2 m
    q = make_plant(**_at(10.0, u=0.0, sensors=sens))
    for _ in range(int(20.0 / q.dt)):
        q.step()
        assert not q.frame.fix_new                          # under water: no GPS


def test_usbl_fix_latency_and_noise_grow_with_slant_range(make_plant):
    sens = {"usbl": {"enabled": True, "interval_s": 5.0, "ship_ned": [0.0, -1500.0, 0.0], "noise_fraction": 0.002,
                     "noise_min_m": 0.1, "latency_s": 0.5, "dropout": 0.0, "sound_speed": 1500.0}}
    p = make_plant(**_at(200.0, u=0.0, environment=DEEP, sensors=sens))
    got = []
    for _ in range(int(63.0 / p.dt)):           # pings at 5, 10 .. 60 s, each in 2.5 s
        p.step()
        f = p.frame
        if f.fix_new:
            got.append((f.fix_source, f.fix_age_us, f.fix_sigma, f.fix_north - p.pos[0]))
    slant = math.hypot(1500.0, 200.0)
    assert len(got) == 12 and all(g[0] == 2 for g in got)
    for _, age, sigma, _ in got:
        assert age == pytest.approx(2.0 * slant / 1500.0 * 1e6 + 0.5e6, abs=p.dt_us + 1e5)   # moved a little
        assert sigma == pytest.approx(0.002 * slant, rel=0.02)


def test_the_node_sends_fixes_as_latitude_and_longitude():
    from plant_sim.plant import Plant, load_plant_config

    cfg = load_plant_config(overrides={"plant": {"initial": {"position_ned": [1234.5, -678.9, 0.2]}},
                                       "sensors": {"gps": {"antenna_depth_m": 1.0, "time_to_fix_s": 0.0,
                                                           "noise_m": 0.0}}})
    plant = Plant(cfg)                  # sampled at step 0: at the surface, no time to fix, a fix now
    link = LocalLink()
    node = PlantNode(plant, link.a)
    node.publish()
    c = Contract()
    rx = {}
    while (got := link.b.recv(0.0)) is not None:
        rx[c.by_id[got[0]].name] = got[1]
    assert {"NAV_DVL", "NAV_FIX_INFO", "NAV_FIX"} <= set(rx)
    v = c["NAV_FIX"].new_values()
    assert c["NAV_FIX"].decode_into(rx["NAV_FIX"], v)
    n, e = Origin(17.0, -162.0).to_ne(v[0], v[1])
    assert (n, e) == pytest.approx((plant.pos[0], plant.pos[1]), abs=0.02)
    info = c["NAV_FIX_INFO"].new_values()
    c["NAV_FIX_INFO"].decode_into(rx["NAV_FIX_INFO"], info)
    assert info[0] == c.choices("NAV_FIX_INFO", "source")["GPS"]
