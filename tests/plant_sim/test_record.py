"""A run's record in either format (plant_sim/record.py): the CSV people read and the .npz that
sil regress keeps read back the same, to the bit; a file of other columns is refused."""

import subprocess
import sys

import numpy as np
import pytest

from plant_sim.record import COLUMNS, find, load, save


def _data() -> np.ndarray:
    rng = np.random.default_rng(7)
    d = rng.normal(size=(50, len(COLUMNS))) * 10.0 ** rng.integers(-12, 12, size=(50, len(COLUMNS)))
    d[3, 32:38] = np.nan                    # the navigation estimate before the first one
    return d


def test_csv_and_npz_read_back_to_the_bit(tmp_path):
    d = _data()
    for ext in (".csv", ".npz"):
        save(tmp_path / f"r{ext}", d)
        back = load(tmp_path / f"r{ext}")
        assert back.shape == d.shape
        assert np.array_equal(back, d, equal_nan=True), ext
    assert find(tmp_path, "r") == tmp_path / "r.npz"      # the .npz first where both are
    assert find(tmp_path, "nothing") is None


def test_a_record_of_other_columns_or_format_is_refused(tmp_path):
    f = tmp_path / "old.csv"
    f.write_text("t,north\n0,1\n")
    with pytest.raises(ValueError, match=r"old.csv: its columns t,north are not this version's"):
        load(f)
    with pytest.raises(ValueError, match=r"r.txt: a record is .csv or .npz, not .txt"):
        save(tmp_path / "r.txt", _data())


def test_the_plant_refuses_a_record_it_cannot_write():
    r = subprocess.run([sys.executable, "-m", "plant_sim", "node", "--bus", "virtual:unused", "--record", "x.txt"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert "--record" in r.stderr and "x.txt: a record is .csv or .npz" in r.stderr
