"""End-to-end protection of the safety-relevant frames: an alive counter and a CRC, as
automotive E2E profiles protect CAN frames (AUTOSAR E2E Profile 1, simplified).

A CAN bus has no sender authentication: anyone on it can send any id. What E2E gives is that
misbehaviour is *visible and bounded*: a corrupted frame fails its CRC, a frame sent twice
repeats its counter, and two senders of one id (a rogue beside the real node) break each
other's sequence. Each is counted by the receiver's codec (``FrameCodec.e2e_stats``) and the
frame is dropped; the nodes turn the counts into an alarm (the autopilot's ``bus`` failsafe, the
plant's heartbeat fault bit). The DBC declares the protected frames: their last two signals are
``e2e_counter`` (8 bit, +1 per frame sent of that id) and ``e2e_crc`` (8 bit), or the last one is
``e2e_crc`` alone where the frame carries its own sequence (AP_SYNC's step).

The CRC is CRC-8 SAE J1850 (polynomial 0x1D, initial value and final XOR 0xFF) over the frame id
(two bytes, little-endian: the data id, so a frame of one id cannot pass as another) and every
payload byte before the CRC.
"""

from __future__ import annotations

MAX_DELTA = 4         # a counter this far ahead is frames lost (counted) and taken; further, a wrong sequence
RESYNC_FRAMES = 4     # a sequence out of step is taken up after this many of its frames in a row (a restart)
# the drop weight (irreversible): AP_EMERGENCY.drop_weight 1 (arm) in this many frames in sequence
# (counters +1 each), then 2 (fire); the release board resets on anything else. At the output
# task's 50 Hz that is 0.2 s of arming
ARM_FRAMES = 10
# PLANT_HEARTBEAT.faults bit 4: the plant saw the bus misbehave (its own ids from another node, a
# second AP_SYNC for a step, the autopilot's protected frames failing their checks); latched
FAULT_BUS = 16


def _table() -> tuple[int, ...]:
    out = []
    for i in range(256):
        c = i
        for _ in range(8):
            c = ((c << 1) ^ 0x1D) & 0xFF if c & 0x80 else (c << 1) & 0xFF
        out.append(c)
    return tuple(out)


TABLE = _table()


def crc8(frame_id: int, data: bytes | bytearray | memoryview, n: int) -> int:
    """CRC-8 SAE J1850 over the frame id (2 bytes LE) and ``data[:n]``. Allocation-free: only
    small ints are made."""
    t = TABLE
    c = t[0xFF ^ (frame_id & 0xFF)]
    c = t[c ^ ((frame_id >> 8) & 0xFF)]
    for i in range(n):
        c = t[c ^ data[i]]
    return c ^ 0xFF
