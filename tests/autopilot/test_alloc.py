"""No allocation per tick: 10 240 ticks with every task due leave no blocks allocated by
files in autopilot/ (tracemalloc, traced from before the warm-up).

A window is a multiple of the scheduler's 1024-entry timing ring, so that its index (and any
counter cycling with it) ends where it began: an int above 256 is an object, one at or below is
CPython's cached small int, and a window ending on the other side counts +-1 block per task that
is not an allocation (10 000 ticks end 260 places on from 500, 20 000 on 20: -9 blocks).

A second window is measured as well, and it is the one that must be empty: an
allocation per tick (or per second of simulated time) leaves thousands of blocks in each window,
while a one-off leaves one block in one window only (a counter passing CPython's cached small ints,
an object made the first time a path runs). The full suite, twice in three runs on this 2-core
machine (not reproduced by the same tests alone, loaded or not), left one such block in 10 000
ticks with the ground link streaming; its file and line are printed so that the next one says
where it is made."""

import pytest

from sil.bench import alloc_windows


def _steady(link: bool, log: bool = False) -> None:
    (first, where1), (second, where2) = alloc_windows(10 * 1024, link=link, log=log)
    if first:
        print(f"one-off blocks in the first window: {first} at {where1}")
    # +-1 block at one line is not an allocation: a float kept between ticks (a fin angle in the
    # actuator list) is the object of whichever line made it last, so a window that ends with it made
    # on another line than where it began counts -1 there and +1 here (`tests/wire` run first:
    # controllers.py:184 +1, on main before issue 36's runaway too). A per-tick allocation leaves
    # >= 10 000 blocks, a per-second one >= 200
    assert -1 <= second <= 1, f"blocks left per 10 000 ticks: {second} at {where2} (first window {first} at {where1})"
    assert first <= 1 or first == second, (first, where1)   # a per-tick allocation is in both windows


@pytest.mark.slow
def test_no_net_allocation_in_10k_ticks():
    _steady(link=False)


@pytest.mark.slow
def test_no_net_allocation_with_the_ground_link_streaming():
    """The link's encoding is pymavlink's; what autopilot/gcs keeps between ticks is bounded."""
    _steady(link=True)



@pytest.mark.slow
def test_no_net_allocation_with_the_flight_log_writing():
    """The log's records after each tick (sil.bench drains its ring to the file from the measuring
    thread: a writer thread's locals alive at a snapshot are not the tick's; the test with the
    thread running failed in CI once on such a local)."""
    _steady(link=False, log=True)
