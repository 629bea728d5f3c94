"""Physics of the assembled plant: signs, hydrostatics, actuators, energy, time, failure."""

import math

import numpy as np
import pytest

from plant_sim.plant import PlantDiverged, euler_to_quat, quat_to_euler

AT_50M = {"position_ned": [0.0, 0.0, 50.0]}


def forward(make_plant, u=2.0, **plant_initial):
    ini = dict(AT_50M, body_velocity=[u, 0.0, 0.0], **plant_initial)
    return make_plant(plant={"initial": ini})


def test_time_is_integer_steps(make_plant):
    p = make_plant()
    for _ in range(7):
        p.step()
    assert p.t_us == 7 * p.dt_us and isinstance(p.t_us, int)


def test_quaternion_euler_roundtrip():
    for angles in [(0.1, -0.3, 2.0), (-1.0, 0.7, -2.5), (0.0, 1.2, 0.0)]:
        assert quat_to_euler(*euler_to_quat(*angles)) == pytest.approx(angles, abs=1e-12)


def test_positive_fore_plane_lifts_and_pitches_nose_up(make_plant):
    p = forward(make_plant)
    i = p.fin_names.index("fore_0")
    p.plane_angle[i] = math.radians(10.0)
    p.plane_angle[p.fin_names.index("fore_180")] = math.radians(10.0)
    acc_up = p.accelerations()
    p.plane_angle[:] = [0.0] * len(p.plane_angle)
    acc_0 = p.accelerations()
    assert acc_up[2] < acc_0[2] - 1e-3   # up force: w_dot more negative
    assert acc_up[4] > acc_0[4] + 1e-4   # nose-up pitch acceleration (fore planes ahead of CoG)


def test_aft_pitch_share_pitches_nose_down_and_heading_share_yaws(make_plant):
    p = forward(make_plant)
    a1 = [i for i, n in enumerate(p.fin_names) if n.startswith("aft_1")]
    a2 = [i for i, n in enumerate(p.fin_names) if n.startswith("aft_2")]
    base = p.accelerations()
    for i in a1 + a2:
        p.plane_angle[i] = math.radians(5.0)          # Eq. 3.1: same angle, net vertical force
    pitch = p.accelerations()
    assert pitch[4] < base[4] - 1e-4 and abs(pitch[5] - base[5]) < 1e-9 and abs(pitch[1] - base[1]) < 1e-9
    for i in a2:
        p.plane_angle[i] = math.radians(-5.0)         # Eq. 3.2: opposite angles, net side force
    yaw = p.accelerations()
    assert abs(yaw[5] - base[5]) > 1e-4
    # what is left in pitch is the fins' extra drag acting through the CoG offset (M_RB couples
    # surge and pitch): under 1 % of the pitch share's effect
    assert abs(yaw[4] - base[4]) < 0.01 * abs(pitch[4] - base[4])


def test_plane_drag_symmetric_and_damping(make_plant):
    """A fin moving up through the water is pushed down (lift opposes the cross-flow)."""
    p = forward(make_plant)
    p.nu[2] = 0.2   # sinking: planes see flow from below and resist it
    with_planes = p.accelerations()[2]
    p.use_planes = False
    without = p.accelerations()[2]
    assert with_planes < without


def test_added_mass_matrix(make_plant):
    p = make_plant()
    ma = p.m_a
    assert np.allclose(ma, ma.T)
    assert np.all(np.linalg.eigvalsh(ma) > 0)
    rho = p.sea.density(p.pos[2])
    bare = rho * math.pi * 0.37 ** 2 * 7.4
    assert bare < ma[1, 1] < 1.5 * bare and bare < ma[2, 2] < 1.5 * bare
    assert ma[0, 0] == pytest.approx(0.1 * 2200.0)
    # aft fins put the added-mass centroid aft of O: sway-yaw coupling negative
    assert ma[1, 5] < 0


def test_trim_neutral_at_trim_depth(make_plant):
    at300 = {"plant": {"initial": {"position_ned": [0.0, 0.0, 300.0]}},       # open water, not in the bottom
             "environment": {"seabed": {"components": [{"type": "flat", "depth": 1000.0}]}}}
    p = make_plant(vehicle={"trim": {"depth": 300.0, "tank_water_l": [30.0, 30.0], "net_buoyancy": 0.0}}, **at300)
    # with the initial tank water equal to the trim water the vehicle is neutral at 300 m
    assert abs(p.net_buoyancy(300.0)) < 1e-6
    p2 = make_plant(vehicle={"trim": {"depth": 300.0, "tank_water_l": [30.0, 30.0], "net_buoyancy": 50.0}},
                    **at300)
    assert p2.net_buoyancy(300.0) == pytest.approx(50.0, abs=1e-6)


def test_pitch_restoring_from_cog_below_cob(make_plant):
    p = make_plant(plant={"initial": dict(AT_50M, euler_deg=[0.0, 10.0, 0.0])})
    assert p.accelerations()[4] < 0.0   # nose-up -> pitched back down
    p = make_plant(plant={"initial": dict(AT_50M, euler_deg=[15.0, 0.0, 0.0])})
    assert p.accelerations()[3] < 0.0   # rolled -> rights itself


def test_vbs_water_forward_pitches_nose_down(make_plant):
    p = make_plant(plant={"initial": AT_50M})
    p.tanks[0].set_state(water_l=50.0, sea_density=p.sea.density(50.0))
    p.tanks[1].set_state(water_l=10.0, sea_density=p.sea.density(50.0))
    p._refresh_mass()
    p.mass.m_tot = p.total_mass()
    p.mass.h_grav = p.mass.h
    assert p.accelerations()[4] < 0.0


def test_floats_at_surface_when_buoyant(make_plant):
    p = make_plant(plant={"initial": {"position_ned": [0.0, 0.0, 5.0]}},
                   vehicle={"trim": {"depth": 0.0, "tank_water_l": [30.0, 30.0], "net_buoyancy": 300.0}})
    for _ in range(int(300 / p.dt)):
        p.step()
    assert -p.radius < p.pos[2] < p.radius   # floating, partly emerged
    assert abs(p.nu[2]) < 0.01
    assert p.altitude_true() > 0


def test_thrust_lag_and_limits(make_plant):
    p = make_plant()
    p.commands.thrust = 1000.0
    steps = round(0.1 / p.dt)
    for _ in range(steps):
        p.step()
    assert p.thrust == pytest.approx(400.0 * (1 - math.exp(-1.0)), rel=1e-9)   # exact lag, tau 0.1 s
    for _ in range(200):
        p.step()
    assert p.thrust == pytest.approx(400.0, rel=1e-6)
    p.commands.thrust = -50.0                  # reversed: within the braking limit
    for _ in range(300):
        p.step()
    assert p.thrust == pytest.approx(-50.0, abs=1e-6)
    p.commands.thrust = -1000.0                # beyond it: vehicle.yaml thruster.min_thrust
    for _ in range(300):
        p.step()
    assert p.thrust_min < 0.0 and p.thrust == pytest.approx(p.thrust_min, abs=1e-6)


def test_plane_rate_limit_lag_and_saturation(make_plant):
    p = make_plant()
    p.commands.planes[:] = [math.radians(30.0)] * len(p.commands.planes)
    for _ in range(round(1.0 / p.dt)):
        p.step()
    assert max(p.plane_angle) <= math.radians(1.0) + 1e-12      # 1 deg/s rate limit
    assert max(p.plane_rate_now) <= math.radians(1.0) + 1e-12
    for _ in range(round(40.0 / p.dt)):
        p.step()
    assert max(p.plane_angle) == pytest.approx(math.radians(20.0), rel=1e-4)   # +-20 deg


def test_nonfinite_command_is_ignored(make_plant):
    p = make_plant()
    p.commands.thrust = float("nan")
    p.commands.planes[0] = float("inf")
    p.step()
    assert math.isfinite(p.thrust) and all(math.isfinite(a) for a in p.plane_angle)


def test_divergence_reports_time_and_state(make_plant):
    p = make_plant()
    p.step()
    p.nu[0] = float("nan")
    with pytest.raises(PlantDiverged) as e:
        p.step()
    msg = str(e.value)
    assert f"t = {2 * p.dt_us} us" in msg and "u=nan" in msg and "north=" in msg


def test_thrust_energy_eq_2_52(make_plant):
    p = forward(make_plant, u=2.0, thrust=200.0)
    p.commands.thrust = 200.0
    n = round(10.0 / p.dt)
    expected = 0.0
    for _ in range(n):
        u0 = p.nu[0]
        p.step()
        expected += 0.5 * (u0 + p.nu[0]) * p.thrust / 0.6 * p.dt
    assert p.energy["thrust"] == pytest.approx(expected, rel=1e-12)
    # the vehicle speeds up from 2 m/s (200 N is more than the drag there): bounds from u
    assert 2.0 * 200.0 / 0.6 * 10.0 < p.energy["thrust"] < p.nu[0] * 200.0 / 0.6 * 10.0


def test_plane_hold_power(make_plant):
    p = forward(make_plant)
    p.commands.planes[0] = math.radians(5.0)
    for _ in range(round(60.0 / p.dt)):
        p.step()
    # after settling: only the 5 W hold power of the one deflected fin
    assert p.power["planes_fore"] == pytest.approx(5.0, abs=0.05)
    assert p.power["planes_aft"] == 0.0


@pytest.mark.slow
def test_payload_mass_loss(make_plant):
    p = make_plant(vehicle={"payload": [{"name": "cable", "mass": 80.0, "volume_l": 0.0,
                                         "position": [0.0, 0.0, 0.0]}]})
    m0 = p.total_mass()
    p.payload_rate[0] = -0.09
    for _ in range(round(100.0 / p.dt)):
        p.step()
    assert m0 - p.total_mass() == pytest.approx(9.0, rel=1e-6)
    for _ in range(round(900.0 / p.dt)):
        p.step()
    assert p.payload_mass[0] == 0.0 and p.payload_rate[0] == 0.0


def test_current_acts_through_relative_velocity(make_plant):
    cur = {"current_ned": [0.5, 0.0, 0.0]}
    p = make_plant(plant={"initial": AT_50M}, environment=cur)
    assert p.accelerations()[0] > 0.0          # at rest in a current: dragged along
    # drifting with the water: no relative flow, so no hydrodynamic force at all
    p = make_plant(plant={"initial": dict(AT_50M, body_velocity=[0.5, 0.0, 0.0])}, environment=cur,
                   vehicle={"hull": {"cog": [0.0, 0.0, 0.0]}})
    p.use_hydrostatics = False
    for _ in range(round(60.0 / p.dt)):
        p.step()
    assert p.nu[0] == pytest.approx(0.5, abs=1e-9) and p.pos[0] == pytest.approx(30.0, rel=1e-9)


def test_scenario_events_act_on_the_plant(make_plant):
    from plant_sim.events import PlantEvents

    p = make_plant(plant={"initial": AT_50M})
    ev = PlantEvents([{"type": "sensor_fault", "t": 0.1, "channel": "depth", "noise_std": 0.0, "bias": 2.0,
                       "dropout": 0.0},
                      {"type": "pump_failure", "t": 0.1, "tank": "fore"},
                      {"type": "current", "t": 0.2, "ned": [0.3, 0.0, 0.0]},
                      {"type": "altimeter_range", "t": 0.2, "range": 1.0}], p)
    p.commands.vbs[0].pump_dir, p.commands.vbs[0].pump_level = 1, 1.0
    for _ in range(20):
        ev.apply_due()
        p.step()
    assert p.frame.depth == pytest.approx(p.pos[2] + 2.0)        # biased depth sensor
    assert p.tanks[0].pump_failed and p.tanks[0].q_pump == 0.0
    assert p.current_ned == [0.3, 0.0, 0.0] and p.sensors.max_range == 1.0
    assert [k for _, k in ev.applied] == ["sensor_fault", "pump_failure", "current", "altimeter_range"]


def test_seabed_clearance_of_the_hull(make_plant):
    """Clearance is the hull's lowest point over the seabed: level, the radius below the axis;
    pitched, the lower end of the hull; past the bottom, negative and counted as contact."""
    p = make_plant(plant={"initial": {"position_ned": [0.0, 0.0, 90.0]}})     # default seabed: flat 100 m
    assert p.seabed_clearance() == pytest.approx(10.0 - p.radius, abs=1e-9)
    theta = math.radians(10.0)
    p.quat[:] = euler_to_quat(0.0, theta, 0.0)                              # nose up: the tail is lowest
    expect = 10.0 - (0.5 * p.length * math.sin(theta) + p.radius * math.cos(theta))
    assert p.seabed_clearance() == pytest.approx(expect, abs=1e-9)
    p.quat[:] = euler_to_quat(0.0, 0.0, 0.0)
    p.pos[2] = 100.0 - 0.5 * p.radius                                       # half the hull's radius in the bottom
    p._check_seabed()
    assert p.seabed_clearance_min == pytest.approx(-0.5 * p.radius, abs=1e-9)
    assert p.seabed_contact_us > 0 and p.seabed_first_contact_us == p.t_us


def test_seabed_check_far_from_the_bottom_only_observes(make_plant):
    """Far from the bottom the check observes only: stepping is the same as with no contact model."""
    a = forward(make_plant)
    b = forward(make_plant)
    b.contact.enabled = b.contact.near = False                                   # no contact force ever
    for _ in range(200):
        a.step()
        b.step()
    assert list(a.pos) == list(b.pos) and list(a.nu) == list(b.nu)
    assert math.isfinite(a.seabed_clearance_min) and a.seabed_contact_us == 0


def _on_the_bottom(make_plant, contact=None, seabed=None, u=0.0, clearance=0.0, heavy_n=500.0, pitch_deg=0.0,
                   dt_us=20000):
    """A hull pitched ``pitch_deg`` whose lowest point is ``clearance`` over the seabed (default
    flat at 100 m), pressed earth-down by ``heavy_n`` (a body force, as if heavy), thrust and planes
    idle."""
    env = {"seabed": {"contact": dict(contact or {})}}
    if seabed is not None:
        env["seabed"].update(seabed)
    theta = math.radians(pitch_deg)
    p = make_plant(plant={"dt_us": dt_us, "initial": {"position_ned": [0.0, 0.0, 10.0],   # placed below
                                                      "body_velocity": [u, 0.0, 0.0],
                                                      "euler_deg": [0.0, pitch_deg, 0.0]}}, environment=env)
    p.pos[2] = p.seabed.depth(0.0, 0.0) - p.radius * math.cos(theta) - clearance
    p.external[0] = -heavy_n * math.sin(theta)          # earth-down in body axes
    p.external[2] = heavy_n * math.cos(theta)
    p._check_seabed()
    return p


def _run(p, seconds):
    low = math.inf
    for _ in range(int(seconds / p.dt)):
        p.step()
        low = min(low, p.seabed_clearance())
    return low


def test_seabed_carries_a_heavy_hull(make_plant):
    """500 N heavy on a flat bottom: it settles 500 N / (3 k) into it (3.3 mm), at rest, level; the
    normal force equals what presses it down."""
    p = _on_the_bottom(make_plant)
    _run(p, 60.0)
    k = p.cfg["environment"]["seabed"]["contact"]["stiffness"]
    w_net = 500.0 - p.net_buoyancy()                 # body force down plus weight minus buoyancy
    assert p.seabed_clearance() == pytest.approx(-w_net / (3 * k), rel=0.05)
    assert max(abs(v) for v in p.nu) < 1e-4
    assert abs(p.euler()[1]) < math.radians(0.05)
    without = _on_the_bottom(make_plant, contact={"enabled": False})
    _run(without, 20.0)
    assert without.seabed_clearance() < -1.0 and without.nu[2] > 0.05     # falls on through it


def test_seabed_stops_a_dive_without_bouncing_higher(make_plant):
    """Onto the bottom at 0.6 m/s: stopped within 0.2 m of penetration, the rebound slower than the
    impact (the damper takes energy), and at rest on it after; the peak force is reported."""
    p = _on_the_bottom(make_plant, clearance=0.5)
    p.nu[2] = 0.6
    low = _run(p, 2.0)
    assert -0.2 < low < -0.02
    fine = _on_the_bottom(make_plant, clearance=0.5, dt_us=10000)          # the same impact, half the step
    fine.nu[2] = 0.6
    assert _run(fine, 2.0) == pytest.approx(low, rel=0.05)
    rebound = 0.0
    for _ in range(int(10.0 / p.dt)):
        p.step()
        rebound = min(rebound, p.nu[2])
    assert -0.6 * 0.6 < rebound <= 0.0
    _run(p, 50.0)
    assert abs(p.nu[2]) < 1e-3 and -0.01 < p.seabed_clearance() < 0.0
    assert p.seabed_force_max > 3000.0


def test_seabed_friction_stops_a_sliding_hull(make_plant):
    """Sliding along the bottom at 1 m/s with no thrust: friction brings it to rest far sooner than
    the water's drag alone (friction 0)."""
    def distance(mu):
        p = _on_the_bottom(make_plant, contact={"friction": mu}, u=1.0, heavy_n=3000.0)
        _run(p, 20.0)
        return p.pos[0], p.nu[0]
    x_mu, u_mu = distance(0.5)
    x_0, u_0 = distance(0.0)
    assert abs(u_mu) < 0.01 and u_0 > 0.1
    assert x_mu < 0.6 * x_0


def test_seabed_normal_follows_the_slope(make_plant):
    """Lying along a 10 deg slope, frictionless, a hull slides down it; with friction 0.5 (> tan 10
    deg) it only creeps, at the speed where the regularised friction, linear below slip_speed,
    balances the down-slope pull: slip_speed * tan 10 deg / 0.5 = 1.8 cm/s (measured 1.76 cm/s,
    0.34 m in 20 s). A true stick (a bristle state) would hold it still; this model does not."""
    slope = {"azimuth_deg": 0.0, "components": [{"type": "flat", "depth": 100.0},
                                                {"type": "incline", "slope_deg": 10.0, "start": -200.0,
                                                 "end": 200.0}]}

    def slid(mu):
        p = _on_the_bottom(make_plant, contact={"friction": mu}, seabed=slope, heavy_n=3000.0, pitch_deg=10.0)
        x0 = p.pos[0]
        _run(p, 20.0)
        return p.pos[0] - x0, p.nu[0]
    x, u = slid(0.0)
    assert x < -20.0 and u < -2.0              # the seabed rises ahead (north): down the slope is south
    x, u = slid(0.5)
    creep = 0.05 * math.tan(math.radians(10.0)) / 0.5
    assert -0.5 < x < 0.0 and u == pytest.approx(-creep, rel=0.1)


def test_seabed_contact_numbers_fit_the_step(make_plant):
    """A stiffness the explicit step cannot take is refused, naming the key and the limit, and so is
    a start inside the bottom (the spring would throw the hull out); damping
    beyond what one step can take is used at that limit (a quarter of a hull end's effective mass a
    step: 10 264 N s/m for the default vehicle, 4 752 without added mass), not refused, since it
    depends on the model's options."""
    import configs
    with pytest.raises(configs.ConfigError, match=r"seabed\.contact\.stiffness.*at most"):
        make_plant(environment={"seabed": {"contact": {"stiffness": 1.0e6}}})
    with pytest.raises(configs.ConfigError, match=r"plant\.initial\.position_ned.*100\.00 m into the seabed"):
        make_plant(plant={"initial": {"position_ned": [0.0, 0.0, 200.0 - make_plant().radius]}})
    make_plant(plant={"initial": {"position_ned": [0.0, 0.0, 200.0]}},
               environment={"seabed": {"contact": {"enabled": False}}})            # passes through, allowed
    p = make_plant(environment={"seabed": {"contact": {"damping": 1.0e5}}})
    assert p.contact.c_max == pytest.approx(10264.0, rel=0.01)
    lean = make_plant(vehicle={"model": {"added_mass": False}})
    assert lean.contact.c_max == pytest.approx(4752.0, rel=0.01)


@pytest.mark.parametrize("w", [0.05, 0.2, 0.6])
def test_every_touch_is_counted_at_the_step(make_plant, w):
    """Clearance and contact are taken at every step, with the points the contact force acts at: a
    brief touch of a buoyant hull is counted to the step (a 10 Hz check reported a 0.67 kN push as
    no contact and +0.003 m of clearance), and the reported minimum is the lowest of any step."""
    p = _on_the_bottom(make_plant, clearance=0.001, heavy_n=-3000.0)        # 3 kN buoyant: bounces off
    p.nu[2] = w
    touching, low, force = 0, math.inf, 0.0
    for _ in range(int(5.0 / p.dt)):
        p.step()
        c = p.seabed_clearance()
        low = min(low, c)
        force = max(force, p.seabed_force)
        touching += c < 0.0 or p.seabed_force > 0.0
    assert touching > 0 and force > 0.0
    assert p.seabed_contact_us == touching * p.dt_us
    assert p.seabed_clearance_min == low < 0.0
    assert p.seabed_force_max == force
    assert p.seabed_clearance() > 0.0                                         # it left the bottom again
    print(f"w {w} m/s: {touching} steps in contact, {-low * 1e3:.1f} mm in, {force:.0f} N")
