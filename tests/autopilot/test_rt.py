"""Real-time options: applied where permitted, a clear message where not, the run goes on."""

import os

import pytest

from autopilot import rt


def test_parse_cpus():
    assert rt.parse_cpus("1") == {1} and rt.parse_cpus("0,2-3") == {0, 2, 3}
    for bad in ("", "3-1", "x", "-1"):
        with pytest.raises(ValueError):
            rt.parse_cpus(bad)


def test_refusals_are_explained(monkeypatch, capsys):
    def no_perm(*a):
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(os, "sched_setscheduler", no_perm)
    out = rt.apply(fifo_priority=50, cpus={10_000})
    assert out["sched_fifo"].startswith("refused: Operation not permitted; needs CAP_SYS_NICE")
    assert out["cpu_affinity"].startswith("refused:") and "CPUs here" in out["cpu_affinity"]
    err = capsys.readouterr().err
    assert "real-time option sched_fifo refused" in err and "running without it" in err
    assert rt.apply(fifo_priority=500)["sched_fifo"].startswith("refused: priority 500 outside [1, 99]")


def test_gc_freeze():
    import gc

    try:
        assert rt.apply(freeze_gc=True)["gc"].startswith("ok: frozen")
        assert gc.get_freeze_count() > 0
    finally:
        gc.unfreeze()


def test_wakeup_latency_is_written_and_held(tmp_path, monkeypatch):
    """The request is the 32-bit value the kernel's PM QoS reads, and the file stays open (closing
    it drops the request); a missing or unwritable device is refused with what to do."""
    import struct

    monkeypatch.setattr(rt, "_held", [])
    dev = tmp_path / "cpu_dma_latency"
    dev.write_bytes(b"")
    assert rt.hold_wakeup_latency(0, str(dev)) == "ok: 0 us, held"
    assert len(rt._held) == 1
    os.fstat(rt._held[0])                                    # still open
    assert struct.unpack("i", dev.read_bytes()) == (0,)
    assert rt.hold_wakeup_latency(0, str(tmp_path / "absent")).startswith("refused: no ")
    assert not (tmp_path / "absent").exists()                # a missing device is not made a file

    def no_perm(*a, **k):
        raise PermissionError(13, "Permission denied")

    for fd in rt._held:
        os.close(fd)
    monkeypatch.setattr(os, "open", no_perm)
    assert "not writable" in rt.hold_wakeup_latency(0, str(dev))


@pytest.mark.slow
def test_wakeup_latency_on_the_command_line(tmp_path):
    """Out of range: exit 2 naming the option. Where this machine has the device and allows it, the
    autopilot's status reports the request held (a 1 s real-time run with no plant: exit 3)."""
    import json
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "autopilot", "run", "--bus", "virtual:wl", "--realtime",
                        "--wakeup-latency", "-1"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "--wakeup-latency" in r.stderr and "allowed 0" in r.stderr
    if not os.access(rt.DMA_LATENCY, os.W_OK):
        pytest.skip(f"{rt.DMA_LATENCY} is not writable here")
    status = tmp_path / "st.json"
    r = subprocess.run([sys.executable, "-m", "autopilot", "run", "--bus", "virtual:wl", "--realtime",
                        "--wakeup-latency", "0", "--start-timeout", "1", "--gcs", "none", "--status-json",
                        str(status)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 3, r.stderr
    assert json.loads(status.read_text())["realtime_options"]["wakeup_latency"] == "ok: 0 us, held"
