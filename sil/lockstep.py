"""Closed loop in one process: plant node and autopilot joined by a bus, stepped in lockstep.

Transport ``local`` hands frames over in memory (configs.wire.LocalLink); ``virtual:NAME`` and
any other bus spec go through python-can. Either way the frames and codecs are the contract's,
so the trajectory is the one two processes produce over the software bus.
"""

from __future__ import annotations

from collections.abc import Callable

from autopilot.core import Autopilot
from autopilot.core import load_config as load_ap_config
from configs.wire import CanPort, Contract, LocalLink, open_bus
from plant_sim.node import PlantNode
from plant_sim.plant import Plant, load_plant_config
from plant_sim.record import COLUMNS, Recorder
from sil.metrics import settle_time

__all__ = ["COLUMNS", "InProcessLoop", "Recorder", "settle_time"]

class InProcessLoop:
    def __init__(self, plant_overrides: dict | None = None, ap_overrides: dict | None = None,
                 transport: str = "local", contract: Contract | None = None) -> None:
        self.contract = contract or Contract()
        self.plant = Plant(load_plant_config(overrides=plant_overrides))
        if transport == "local":
            link = LocalLink()
            p_port, a_port = link.a, link.b
            self._buses = ()
        else:
            b1, b2 = open_bus(transport), open_bus(transport)
            ids = list(self.contract.by_id)
            p_port, a_port = CanPort(b1, ids), CanPort(b2, ids)
            self._buses = (b1, b2)
        self.node = PlantNode(self.plant, p_port, self.contract)
        self.ap = Autopilot(load_ap_config(overrides=ap_overrides), a_port, self.contract, lockstep=True)
        self.ap.end_with_plant = True        # the harness: the plant's end is the run's
        # the launch point, as an operator enters it before the dive: where the plant starts (unless
        # the autopilot's own overrides say otherwise); from here on the autopilot navigates itself
        nav_over = (ap_overrides or {}).get("navigation") or {}
        if "start_north_m" not in nav_over and "start_east_m" not in nav_over:
            n = self.ap.cfg["navigation"]
            self.ap.nav.reset(self.plant.pos[0], self.plant.pos[1], n["start_sigma_m"])
        self.events: list[tuple[int, Callable[[InProcessLoop], None]]] = []

    def at(self, t_s: float, fn: Callable[[InProcessLoop], None]) -> None:
        """Run ``fn(loop)`` before the plant step at time ``t_s``."""
        self.events.append((int(round(t_s * 1e6)), fn))
        self.events.sort(key=lambda e: e[0])

    def prime(self) -> None:
        """One exchange without stepping the plant, so the autopilot knows the state at t = 0."""
        self.node.publish()
        self.exchange()

    def exchange(self) -> None:
        """The autopilot answers the step just published; the plant applies its answer. What waited
        for the autopilot before it, such as a copy of an earlier step the plant re-sent after a
        pause, it answers again without flying it (``Autopilot.lockstep_once``)."""
        if not self.ap.lockstep_once(timeout_s=1.0):
            raise RuntimeError("autopilot did not answer in lockstep")
        self.node.wait_sync(self.plant.step_index)

    def run(self, duration_s: float, record: bool = True) -> Recorder:
        steps = int(round(duration_s * 1e6 / self.plant.dt_us))
        rec = Recorder(steps if record else 0)
        node, ap, plant = self.node, self.ap, self.plant
        ev = list(self.events)
        if record:
            rec.record(plant, ap, self.node.nav_estimate())
        for _ in range(steps):
            while ev and ev[0][0] <= plant.t_us:
                ev.pop(0)[1](self)
            if ap.answered_step != plant.step_index & 0xFFFF:     # prime() may have exchanged it
                node.publish()
                self.exchange()
            plant.step()
            if record:
                rec.record(plant, ap, self.node.nav_estimate())
        return rec

    def close(self) -> None:
        for b in self._buses:
            b.shutdown()
