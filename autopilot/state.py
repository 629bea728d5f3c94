"""The autopilot's view of the vehicle and its outputs: preallocated, filled in place."""

from __future__ import annotations

import math

N_FINS = 6
N_TANKS = 2
N_FWD = 8                      # forward sonar beams the autopilot takes (NAV_FORWARD beam index)


class Sensors:
    """Latest decoded measurements (SI) and when each group last arrived (us, internal time)."""

    __slots__ = ("pressure", "depth", "altitude_range", "altitude", "invalid", "leak", "roll", "pitch", "yaw",
                 "p", "q", "r", "u", "v", "w", "north", "east", "z_rate", "fin", "thrust", "tank_p_air",
                 "tank_p_charge", "tank_water", "tank_flow", "energy_used", "power", "battery", "plant_state",
                 "plant_said_stopped", "plant_faults", "t_depth", "t_altitude", "t_attitude",
                 "t_tanks", "t_plant", "t_rx", "step", "time_us", "frames", "bad_frames", "unknown_frames",
                 "impostor_frames", "depth_rejected", "altitude_rejected", "beams", "t_beams", "forward_range",
                 "forward_depression", "t_forward", "depth_ok", "altitude_ok", "attitude_ok", "velocity_ok",
                 "u_water", "v_water", "w_water", "dvl_lock", "t_dvl", "fix_source", "fix_age_us", "fix_sigma",
                 "fix_info_seq", "fix_lat", "fix_lon", "t_fix", "fixes")

    def __init__(self) -> None:
        self.pressure = self.depth = 0.0
        self.altitude_range = self.altitude = -1.0
        self.invalid = 0xFF            # NAV_ALTITUDE's validity bits as sent (their names: the DBC's VAL_)
        # the plant's validity flags, decoded from ``invalid`` by the bus I/O (busio.BusIO)
        self.depth_ok = self.altitude_ok = self.attitude_ok = self.velocity_ok = False
        self.leak = 0
        self.roll = self.pitch = self.yaw = 0.0
        self.p = self.q = self.r = 0.0
        self.u = self.v = self.w = 0.0
        self.z_rate = 0.0
        self.fin = [0.0] * N_FINS
        self.thrust = 0.0
        self.tank_p_air = [0.0] * N_TANKS
        self.tank_p_charge = [0.0] * N_TANKS
        self.tank_water = [0.0] * N_TANKS
        self.tank_flow = [0.0] * N_TANKS
        self.energy_used = self.power = 0.0
        self.battery = 100.0
        self.plant_state = 0
        self.plant_said_stopped = False   # a PLANT_HEARTBEAT with state 3 came (not undone by later ones)
        self.plant_faults = 0
        self.t_depth = self.t_altitude = self.t_attitude = self.t_tanks = self.t_plant = -1
        self.t_rx = -1                 # any good frame from the plant
        self.step = -1
        self.time_us = 0
        self.frames = self.bad_frames = self.unknown_frames = 0
        self.impostor_frames = 0       # frames of the autopilot's own ids, sent by another node
        self.depth_rejected = 0        # NAV_DEPTH samples out of the plausibility gate
        self.altitude_rejected = 0     # NAV_ALTITUDE samples whose range grew implausibly
        self.beams = [-1.0] * 4        # DVL beam ranges fore, aft, port, starboard (m); -1: no return
        self.forward_range = [-1.0] * N_FWD      # forward sonar, per beam (m); -1: no return
        self.forward_depression = [0.0] * N_FWD  # each beam below the hull's x axis (rad)
        self.t_forward = [-1] * N_FWD            # when each beam last reported
        self.t_beams = -1
        self.u_water = self.v_water = self.w_water = 0.0   # DVL water track, body axes (NAV_DVL)
        self.dvl_lock = 0              # the DVL's lock (names: the DBC's VAL_ of NAV_DVL lock)
        self.t_dvl = -1
        self.fix_source = 0            # the last NAV_FIX_INFO: source (VAL_ of NAV_FIX_INFO source), age, 1-sigma
        self.fix_age_us = 0
        self.fix_sigma = 0.0
        self.fix_info_seq = -1
        self.fix_lat = self.fix_lon = 0.0   # the last NAV_FIX (deg)
        self.t_fix = -1                # when it came
        self.fixes = 0                 # fixes received

    @property
    def altitude_valid(self) -> bool:
        return self.altitude_ok and self.altitude >= 0.0

    def mark_valid(self) -> None:
        """Every sensor flagged valid (benches and tests that fill the measurements by hand)."""
        self.invalid = 0
        self.depth_ok = self.altitude_ok = self.attitude_ok = self.velocity_ok = True

    def derive(self) -> None:
        """Vertical speed and vertical altitude from the body measurements."""
        sp, cp = math.sin(self.pitch), math.cos(self.pitch)
        sr, cr = math.sin(self.roll), math.cos(self.roll)
        self.z_rate = -self.u * sp + self.v * sr * cp + self.w * cr * cp
        # the beam follows the hull's z axis: vertical distance is range * cos(roll) cos(pitch)
        self.altitude = self.altitude_range * cr * cp if self.altitude_range >= 0.0 else -1.0


class Actuators:
    """Commands to send: thrust (N), fins (rad), and per VBS the hardware commands."""

    __slots__ = ("thrust", "fin", "pump_level", "pump_dir", "ff_open", "valves", "drop_weight")

    def __init__(self) -> None:
        self.thrust = 0.0
        self.fin = [0.0] * N_FINS
        self.pump_level = [0.0] * N_TANKS
        self.pump_dir = [0] * N_TANKS
        self.ff_open = [0.0] * N_TANKS
        self.valves = [0] * N_TANKS
        self.drop_weight = 0           # 1: release (latched by the failsafes)

    def neutral(self) -> None:
        self.thrust = 0.0
        for i in range(N_FINS):
            self.fin[i] = 0.0
        for i in range(N_TANKS):
            self.pump_level[i] = 0.0
            self.pump_dir[i] = 0
            self.ff_open[i] = 0.0
            self.valves[i] = 0


class Targets:
    """What the active mode asks the controllers for (SI; None-free: flags say what is used)."""

    __slots__ = ("speed", "depth", "depth_rate", "use_depth", "pitch", "heading", "use_heading", "fore_fixed",
                 "use_fore_fixed",
                 "thrust_off", "climb", "planes_enabled", "manoeuvre", "brake", "no_heavier", "lift",
                 "pitch_manoeuvre", "carrot", "w_need", "carry_cap", "cruise")

    def __init__(self) -> None:
        self.speed = 0.0
        self.depth = 0.0
        self.depth_rate = 0.0          # rate of the depth set point (m/s): feed-forward for the D term
        self.use_depth = False
        self.pitch = 0.0
        self.heading = 0.0
        self.use_heading = True
        self.fore_fixed = 0.0
        self.use_fore_fixed = True
        self.thrust_off = True
        self.climb = False
        self.planes_enabled = True     # False: planes neutral, depth and pitch left to the VBS
        self.manoeuvre = False         # the planes fly a commanded manoeuvre: not a trim error for the VBS
        self.brake = True              # the speed loop may reverse the thruster (not while surfacing)
        self.no_heavier = False        # descending over terrain: the VBS may not make the vehicle heavier
        self.w_need = 0.0              # the vertical speed the path needs now (m/s, down +): the VBS's carry
        self.carry_cap = 1e9           # ... whose share (kg a tank) the tanks can take back within the preview
        self.cruise = 0.0              # the mode's set speed before a speed assist (m/s): the VBS's unload reads it
        self.carrot = False            # the depth set point is a carrot short of the mode's: no integration
        self.lift = False              # too deep with the bow planes full up, not rising: the VBS lifts,
                                       #   whatever the gate
        self.pitch_manoeuvre = False   # a commanded pitch (a climb or dive over terrain): the stern planes'
                                       #   deflection holds it, not a pitch trim error for the VBS

    def clear_hints(self) -> None:
        """No manoeuvre, VBS hint or carrot: what a mode that does not fly a depth says."""
        self.manoeuvre = self.no_heavier = self.lift = self.pitch_manoeuvre = self.carrot = False
        self.w_need = self.cruise = 0.0
        self.carry_cap = 1e9
