import os
import stat

import pytest

from autopilot.fileio import write_atomically


def test_new_file_is_whole_and_readable(tmp_path):
    p = tmp_path / "params.yaml"
    write_atomically(p, "a: 1\n")
    assert p.read_text() == "a: 1\n"
    assert stat.S_IMODE(p.stat().st_mode) == 0o644
    assert os.listdir(tmp_path) == ["params.yaml"]          # no temporary file left beside it


def test_rewrite_keeps_permissions(tmp_path):
    p = tmp_path / "params.yaml"
    p.write_text("old\n")
    p.chmod(0o600)
    write_atomically(p, "new\n")
    assert p.read_text() == "new\n" and stat.S_IMODE(p.stat().st_mode) == 0o600


def test_failed_write_leaves_the_old_file(tmp_path, monkeypatch):
    p = tmp_path / "params.yaml"
    p.write_text("old\n")

    def no_rename(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", no_rename)
    with pytest.raises(OSError):
        write_atomically(p, "new\n")
    assert p.read_text() == "old\n" and os.listdir(tmp_path) == ["params.yaml"]
