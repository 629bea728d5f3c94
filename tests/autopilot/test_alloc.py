"""No allocation per tick: 10 000 ticks with every task due leave no blocks allocated by
files in autopilot/ (tracemalloc, traced from before the warm-up)."""

import pytest

from sil.bench import alloc_blocks


@pytest.mark.slow
def test_no_net_allocation_in_10k_ticks():
    assert alloc_blocks(10_000) == 0


@pytest.mark.slow
def test_no_net_allocation_with_the_ground_link_streaming():
    """The link's encoding is pymavlink's; what autopilot/gcs keeps between ticks is bounded."""
    assert alloc_blocks(10_000, link=True) == 0
