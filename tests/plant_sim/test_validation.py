"""Appendix A/B, Fig. 5.3, Fig. 2.7 and top speed: each row of `python -m plant_sim validate` is a test."""

import math

import pytest

from plant_sim import validate

A = {r["id"]: r for r in validate.appendix_a()}
B = {r["id"]: r for r in validate.appendix_b()}


@pytest.mark.parametrize("rid", [k for k in A if not k.startswith("A.3")])
def test_appendix_a_within_tolerance(rid):
    r = A[rid]
    # 5 % (RESULTS.md: the thesis' A.1/A.2 positions are ~3 % above what m = 2200 kg allows);
    # for a value printed with one significant figure the tolerance is its printed precision.
    assert r["tolerance"] >= 0.05
    assert r["holds"], r


@pytest.mark.parametrize("rid", list(B))
def test_appendix_b_within_tolerance(rid):
    r = B[rid]
    assert r["tolerance"] == (0.05 if rid.startswith("fig5.3") else 0.01)
    assert r["holds"], r


def test_table_5_2_static_and_expanded_pressures():
    """Table 5.2 (Boyle's law with the charge tank's 30 L as extra volume when its valve is open both
    ways): 200 % and 66.6 % static, 133.3 % and 80 % expanded, from the pump's own flow and the charge
    orifice's equalisation, not set by hand."""
    rows = {r["id"]: r for r in validate.table_5_2()}
    assert set(rows) == {f"table5.2.{m}.{v}" for m in ("static", "expanded") for v in ("V2", "V3")}
    for r in rows.values():
        assert r["holds"], r
    assert abs(rows["table5.2.expanded.V2"]["ours"] - 400.0 / 3.0) < 0.05      # 4/3 P1, Eq. 5.11
    assert abs(rows["table5.2.expanded.V3"]["ours"] - 80.0) < 0.05             # 4/5 P1, Eq. 5.12


def test_a1_matches_one_dimensional_estimate():
    """Independent check of A.1: integrate m u_dot = 25 - 0.5 rho Cd S u^2 finely by hand."""
    m, rho, cd, r, L = 2200.0, 1022.7, 0.003, 0.37, 7.4
    k = 0.5 * rho * cd * 2 * math.pi * r * (r + L)
    u = x = 0.0
    dt = 1e-3
    for _ in range(30000):
        a = (25.0 - k * u * u) / m
        x += u * dt + 0.5 * a * dt * dt
        u += a * dt
    assert A["A.1.u"]["ours"] == pytest.approx(u, rel=1e-4)   # our RK2 vs a 1 ms Euler: 1e-4
    assert A["A.1.x"]["ours"] == pytest.approx(x, rel=1e-3)


def test_a3_deviation_is_the_roll_damping():
    """A.3 is off because the thesis' numbers need ~3.6x Eq. 2.24's roll damping.

    With Eq. 2.24 kept, ours differs by more than 20 %; with the damping scaled by 3.6 the
    thesis' p and p_dot are reproduced within 5 %, which is what RESULTS.md predicts.
    """
    assert A["A.3.p"]["rel_error"] > 0.2
    from plant_sim.plant import Plant, load_plant_config

    plant = Plant(load_plant_config(overrides=validate.appendix_a_overrides()))
    assert plant._dk * 1022.7 == pytest.approx(1.336, rel=0.01)  # Eq. 2.24 coefficient
    d = list(plant._drag)          # (X, Y, Z, K, M, N) drag constants; K is Eq. 2.24's
    d[3] *= 3.6
    plant._drag = tuple(d)
    plant.external[3] = 10.0
    for _ in range(1500):
        plant.step()
    assert plant.nu[3] == pytest.approx(1.279, rel=0.05)
    assert plant.accelerations()[3] == pytest.approx(0.014, rel=0.10)  # printed as 0.014: +-0.0005


def test_top_speed_is_drag_balance():
    """Reported, not judged: but it must be the speed where drag balances 400 N."""
    u = validate.top_speed(400.0)
    assert 3.3 < u < 3.8
    from plant_sim.plant import Plant, load_plant_config

    plant = Plant(load_plant_config(overrides={"plant": {"initial": {"position_ned": [0, 0, 50.0],
                                                                      "body_velocity": [u, 0, 0],
                                                                      "thrust": 400.0}}}))
    plant.commands.thrust = 400.0
    assert abs(plant.accelerations()[0]) < 1e-4


def test_buoyancy_shape():
    curve = validate.buoyancy_curve(step=5.0)
    peak, zero = validate.buoyancy_features(curve)
    assert 350.0 <= peak <= 650.0          # thesis: "peaking near 500 m"
    assert zero == pytest.approx(2000.0, rel=0.10)  # thesis: "negative around 2000 m"
    # with the STAR II compressibility the net buoyancy only grows (RESULTS.md quirk)
    star = validate.buoyancy_curve(compressibility=2.63e-6, step=50.0)
    assert all(b2 >= b1 - 1e-9 for (_, b1), (_, b2) in zip(star[20:], star[21:]))
    assert validate.buoyancy_features(star)[1] is None


FULL = {"model": {"added_mass": True, "coriolis": True, "added_mass_coriolis": True, "planes": True,
                  "hydrostatics": True}}


@pytest.mark.parametrize("vehicle", [None, FULL], ids=["default", "with_munk"])
def test_convergence_halving_dt(vehicle):
    c = validate.convergence(vehicle_overrides=vehicle)
    assert c["max_relative_change"] < 1e-3, c["relative_change"]
    # the manoeuvre really moved: dived, turned, changed speed
    north, east, down, roll, pitch, yaw, u = c["final_state"][:7]
    assert abs(down - 50.0) > 1.0 and abs(yaw) > 0.05 and u > 1.6
