"""Seawater tables, seabed profiles, altimeter, section data and sensors."""

import math
import random

import gsw
import pytest

import configs
from plant_sim.foil import SectionError, SectionTable, read_section_csv
from plant_sim.seabed import Seabed, SeabedError
from plant_sim.seawater import Seawater
from plant_sim.sensors import Channel, Normal

ENV = configs.load("environment", configs.path("environment.yaml"))


@pytest.fixture(scope="module")
def sea():
    return Seawater.from_config(ENV, 101325.0)


def test_density_matches_teos10(sea):
    lat, lon = 17.0, -162.0
    for z, t, sp in [(0.0, 26.0, 34.90), (1000.0, 4.2, 34.50), (4000.0, 1.5, 34.69)]:
        p = gsw.p_from_z(-z, lat)
        sa = gsw.SA_from_SP(sp, p, lon, lat)
        rho = gsw.rho(sa, gsw.CT_from_t(sa, t, p), p)
        # our sea pressure is integrated with g = 9.81 instead of gsw's 9.786 at 17 N, so at
        # 4000 m it is 0.25 % higher and the in-situ density ~2e-5 higher: 5e-5 covers that
        assert sea.density(z) == pytest.approx(float(rho), rel=5e-5)


def test_pressure_consistent_with_teos10(sea):
    for z in (100.0, 1000.0, 4000.0):
        p_gsw = gsw.p_from_z(-z, 17.0) * 1e4 + 101325.0
        assert sea.pressure(z) == pytest.approx(p_gsw, rel=2e-3)   # g 9.81 vs 9.786 at 17 N: 0.2 %


def test_depth_from_pressure_inverts(sea):
    for z in (0.5, 12.3, 999.9, 4321.0):
        assert sea.depth_from_pressure(sea.pressure(z)) == pytest.approx(z, abs=1e-6)


def test_constant_model():
    env = configs.deep_merge(ENV, {"density": {"model": "constant", "constant": 1022.7}})
    s = Seawater.from_config(env, 101325.0)
    assert s.density(3000.0) == 1022.7
    assert s.pressure(100.0) == pytest.approx(101325.0 + 1022.7 * 9.81 * 100.0)


def test_seabed_components():
    bed = Seabed({"azimuth_deg": 0.0, "components": [
        {"type": "flat", "depth": 100.0},
        {"type": "incline", "slope_deg": 15.0, "start": 50.0, "end": 150.0},
        {"type": "sinusoid", "amplitude": 2.0, "wavelength": 75.0, "phase_deg": 0.0}]})
    assert bed.depth(0.0, 0.0) == pytest.approx(100.0)
    assert bed.depth(100.0, 7.0) == pytest.approx(100.0 - 50.0 * math.tan(math.radians(15.0))
                                                  + 2.0 * math.sin(2 * math.pi * 100.0 / 75.0))
    assert bed.depth(300.0, 0.0) == pytest.approx(100.0 - 100.0 * math.tan(math.radians(15.0))
                                                  + 2.0 * math.sin(2 * math.pi * 300.0 / 75.0))


def test_seabed_piecewise_and_csv(tmp_path):
    f = tmp_path / "bed.csv"
    f.write_text("# survey line\ndistance_m,depth_m\n0,50\n100,40\n200,60\n")
    bed = Seabed({"azimuth_deg": 90.0, "components": [{"type": "csv", "file": str(f)}]})
    assert bed.depth(0.0, 50.0) == pytest.approx(45.0)       # azimuth 90: varies to the east
    assert bed.depth(1e6, 150.0) == pytest.approx(50.0)
    assert bed.depth(0.0, 500.0) == pytest.approx(60.0)      # held beyond the end
    f.write_text("distance_m,depth_m\n0,50\n0,40\n")
    with pytest.raises(SeabedError, match="must increase"):
        Seabed({"azimuth_deg": 0.0, "components": [{"type": "csv", "file": str(f)}]})


def test_altimeter_range_with_pitch():
    bed = Seabed({"azimuth_deg": 0.0, "components": [{"type": "flat", "depth": 60.0}]})
    assert bed.range_along(0, 0, 50.0, 0, 0, 1.0, 200.0) == pytest.approx(10.0)
    th = math.radians(20.0)
    assert bed.range_along(0, 0, 50.0, math.sin(th), 0, math.cos(th), 200.0) == pytest.approx(10.0 / math.cos(th))
    assert bed.range_along(0, 0, 50.0, 0, 0, 1.0, 5.0) == -1.0   # beyond max range


def test_section_table_symmetric_and_matches_data():
    rows = read_section_csv(configs.path("sections/naca0021_re700k.csv"))
    tab = SectionTable(rows)
    for a, cl, cd in rows:
        c = tab.coefficients(math.radians(a))
        assert c == pytest.approx((cl, cd), abs=1e-9)
        c_neg = tab.coefficients(math.radians(-a))
        assert c_neg == pytest.approx((-cl if a not in (0.0, 180.0) else 0.0, cd), abs=1e-9)


def test_section_table_bad_file(tmp_path):
    f = tmp_path / "s.csv"
    f.write_text("alpha_deg,cl,cd\n0,0,0.01\n90,0.1,x\n")
    with pytest.raises(SectionError, match="row 3"):
        read_section_csv(f)


CH = {"noise_std": 0.0, "bias": 0.0, "latency_ms": 0.0, "dropout": 0.0}


def test_channel_ideal_passthrough():
    c = Channel(CH, 2, 20000, Normal(1))
    out = [0.0, 0.0]
    assert c.sample([1.5, -2.0], out) and out == [1.5, -2.0]


def test_channel_noise_is_seeded_and_has_its_std():
    cfg = dict(CH, noise_std=0.5, bias=1.0)

    def draw(seed):
        c = Channel(cfg, 1, 20000, Normal(seed))
        out = [0.0]
        vals = []
        for _ in range(4000):
            c.sample([10.0], out)
            vals.append(out[0])
        return vals

    a, b = draw(7), draw(7)
    assert a == b
    mean = sum(a) / len(a)
    std = math.sqrt(sum((v - mean) ** 2 for v in a) / len(a))
    assert mean == pytest.approx(11.0, abs=0.05) and std == pytest.approx(0.5, rel=0.05)  # 4000 samples: ~2 % sd


def test_normal_draws_what_random_gauss_draws():
    # the channels' own gauss (compiled in the native build) is CPython's: the same values in the
    # same order, interleaved with uniform draws as the channels interleave them (dropouts)
    ours, ref = Normal(42), random.Random(42)
    for k in range(5001):
        if k % 7 == 3:
            assert ours.random() == ref.random()
        else:
            assert ours.gauss(0.5, 2.0) == ref.gauss(0.5, 2.0)


def test_channel_latency_and_dropout():
    c = Channel(dict(CH, latency_ms=60.0), 1, 20000, Normal(1))   # 3 steps
    out = [0.0]
    seen = []
    for k in range(6):
        ok = c.sample([float(k)], out)
        seen.append(out[0] if ok else None)
    assert seen == [None, None, None, 0.0, 1.0, 2.0]
    c = Channel(dict(CH, dropout=0.25), 1, 20000, Normal(3))
    lost = sum(not c.sample([1.0], out) for _ in range(8000))
    assert lost / 8000 == pytest.approx(0.25, abs=0.02)   # binomial sd 0.005
