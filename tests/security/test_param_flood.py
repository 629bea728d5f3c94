"""A flood of PARAM_SETs (signing off, an authorised system id): before, 1000 a second were all
applied and the file written up to 50 times a second, and their replies starved the streams (no
HEARTBEAT for 15 s). Now at most mavlink.max_param_sets_per_s are taken, the file is written at
most every mavlink.param_save_period_s, and the heartbeat goes first whatever is queued."""

from pymavlink.dialects.v20 import common as mav


def _fake_wall(s):
    """A wall clock that moves 1 ms each time it is read (about once per message handled and per
    telemetry run), as in tests/gcs/test_link.py's bandwidth test: the wall-clock limits then do
    not depend on the machine's load. The bounds below use the wall time it measured."""
    wall = [s.link.wall_ns()]

    def clock():
        wall[0] += 1_000_000
        return wall[0]

    link = s.link
    link.wall_ns = clock
    link.transport._tokens_ns[0] = link.params._set_tokens_ns[0] = wall[0]
    link.transport._tokens[0] = 0.0
    link.params._saved_ns = wall[0]
    return wall


def test_a_param_set_flood_is_bounded_and_the_heartbeat_kept(session, tmp_path):
    pf = tmp_path / "params.yaml"
    s = session(param_file=str(pf), ap_overrides={"mavlink": {"max_msgs_per_s": 100.0}})
    s.run(1.0)
    s.collect()
    s.inbox.clear()
    wall = _fake_wall(s)
    w0 = wall[0]
    link = s.link
    saves0, sets0 = link.stats["param_saves"], link.stats["param_sets"]
    sent = 0
    for k in range(100):                       # 10 s of simulated time
        for j in range(50):                    # 500 sets a simulated second
            s.gcs.mav.param_set_send(1, 1, b"DEPTH_KP", 4.0 + 0.5 * ((k + j) % 2), mav.MAV_PARAM_TYPE_REAL32)
            sent += 1
        s.run(0.1)
    s.collect()
    wall_s = (wall[0] - w0) * 1e-9
    taken = link.stats["param_sets"] - sets0
    too_fast = link.stats["param_sets_too_fast"]
    # at most the rate over the wall time, plus its one-second burst. Measured: 139 taken of
    # 5000 (the old link took all 5000, wrote the file 400 times and sent no heartbeat in 10 s)
    assert taken <= 20 + 20 * wall_s + 1, (taken, wall_s)
    assert too_fast >= sent - taken - 5 * 16 and too_fast > 4000     # the rest were counted, not taken
    saves = link.stats["param_saves"] - saves0
    assert saves <= 1 + wall_s / 1.0, saves     # at most one write a period (was one a tick: ~500)
    hb = [m for m in s.inbox if m.get_type() == "HEARTBEAT"]
    assert len(hb) >= 9, len(hb)                # 1 Hz of simulated time, whatever else was queued
    assert any("parameter sets too fast" in t for t in s.texts())
    # what was taken is on file at exit
    s.close()
    assert f"DEPTH_KP: {s.ap.cfg['depth']['kp_deg_per_m']!r}" in pf.read_text()
