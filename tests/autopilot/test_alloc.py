"""No allocation per tick: 10 000 ticks with every task due leave no blocks allocated by
files in autopilot/ (tracemalloc, traced from before the warm-up)."""

from sil.bench import alloc_blocks


def test_no_net_allocation_in_10k_ticks():
    assert alloc_blocks(10_000) == 0
