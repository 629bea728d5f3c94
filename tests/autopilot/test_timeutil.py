import pytest

from autopilot.clock import LockstepClock
from autopilot.timeutil import Unwrapper, u32, u32_after, u32_diff


@pytest.mark.parametrize("a,b,d", [(5, 3, 2), (3, 5, -2), (0, 0xFFFFFFFF, 1), (0xFFFFFFFF, 0, -1),
                                   (10, 0xFFFFFFF0, 26), (0x7FFFFFFF, 0, 0x7FFFFFFF), (0x80000000, 0, -0x80000000)])
def test_u32_diff_across_wrap(a, b, d):
    assert u32_diff(a, b) == d


def test_u32_after_across_wrap():
    assert u32_after(3, 0xFFFFFFFE)
    assert not u32_after(0xFFFFFFFE, 3)
    assert not u32_after(7, 7)


def test_unwrapper_is_monotonic_across_wraps():
    un = Unwrapper()
    t = 0xFFFFFF00
    out = []
    for _ in range(3 * 64):
        out.append(un.update(u32(t)))
        t += 0x4000000   # 2^26 us steps: three wraps
    assert all(b - a == 0x4000000 for a, b in zip(out, out[1:]))
    assert out[-1] > 1 << 33


def test_lockstep_clock_ignores_a_stale_time():
    c = LockstepClock()
    assert c.set_wire(0xFFFFFFF0) == 0xFFFFFFF0
    assert c.set_wire(0x10) == 0xFFFFFFF0 + 0x20    # across the wrap
    assert c.set_wire(0x08) == 0xFFFFFFF0 + 0x20    # older frame: time does not go back


def test_time_that_goes_back_is_refused_and_counted():
    """100, 80, 120: 80 is refused (counted), and 120 is 20 us after 100, not 40 after 80 (which
    put a lockstep autopilot 58.6 s ahead of its plant with one forged PLANT_TIME)."""
    un = Unwrapper()
    assert [un.update(x) for x in (100, 80, 120)] == [100, 100, 120]
    assert un.backward == 1
    assert un.update(120) == 120 and un.backward == 1          # the same time again is not backwards
