"""Plant-side scenario events (mass loss, currents, sensor faults, pump failure), applied by time."""

from __future__ import annotations

from plant_sim.plant import Plant

PLANT_EVENTS = ("payload_rate", "current", "altimeter_range", "sonar_range", "pump_failure", "sensor_fault", "leak",
                "air_leak")


class PlantEvents:
    def __init__(self, events: list[dict], plant: Plant) -> None:
        self.pending = sorted((e for e in events if e["type"] in PLANT_EVENTS), key=lambda e: e["t"])
        self.plant = plant
        for e in self.pending:        # check names now, not at the event's time
            if e["type"] == "payload_rate" and e["name"] not in plant.payload_names:
                raise ValueError(f"event payload_rate at {e['t']} s: no payload {e['name']!r}; "
                                 f"the vehicle carries {plant.payload_names}")
        self.applied: list[tuple[float, str]] = []

    def apply_due(self) -> None:
        p = self.plant
        t = p.t_us * 1e-6
        while self.pending and self.pending[0]["t"] <= t + 1e-9:
            e = self.pending.pop(0)
            kind = e["type"]
            if kind == "payload_rate":
                p.payload_rate[p.payload_names.index(e["name"])] = e["rate"]
            elif kind == "current":
                p.current_ned = [float(c) for c in e["ned"]]
            elif kind == "altimeter_range":
                p.sensors.max_range = e["range"]
            elif kind == "sonar_range":
                if e["sonar"] == "dvl":
                    p.sensors.dvl_range = e["range"]
                else:
                    p.sensors.fwd_range = e["range"]
            elif kind == "sensor_fault":
                ch = getattr(p.sensors, e["channel"])
                ch.noise, ch.bias, ch.dropout = e["noise_std"], e["bias"], e["dropout"]
                ch.ideal = ch.noise == 0.0 and ch.bias == 0.0 and ch.delay == 0 and ch.dropout == 0.0
                ss = p.sensors
                ss.all_ideal = ss.all_ideal and ch.ideal
            elif kind == "pump_failure":
                for tank in p.tanks:
                    if tank.name == e["tank"]:
                        tank.pump_failed = True
            elif kind == "leak":
                p.leak = 1                      # the leak sensor of the pressure hull reads wet
            elif kind == "air_leak":
                for tank in p.tanks:
                    if tank.name == e["tank"]:
                        if e["from"] == "charge":
                            tank.leak_charge = e["rate"]
                        else:
                            tank.leak_air = e["rate"]
            self.applied.append((t, kind))
