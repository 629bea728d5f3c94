# The autopilot's MAVLink parameters: NAME (at most 16 characters) -> key in configs/autopilot.yaml.
# Type, unit, bounds and text come from configs/schema/autopilot.yaml; a text choice is sent as an
# INT32 (its index in the schema's choices), a bool as 0/1. The table in docs/parameters.md is made
# from this file (`python -m autopilot params --markdown`), and a test keeps the two equal.
parameters:
  ARM_AT_START: start_armed                 # read at start: a set takes effect at the next start
  VEH_LENGTH: vehicle_length
  FIN_LIMIT_DEG: fins.limit_deg
  FIN_MIX: fins.mix
  FIN_YAW_RSV: fins.yaw_reserve_deg
  THR_KP: thrust.kp
  THR_KI: thrust.ki
  THR_MIN: thrust.min
  THR_MAX: thrust.max
  THR_BRK_MARGIN: thrust.brake_margin_mps
  DEPTH_KP: depth.kp_deg_per_m
  DEPTH_KI: depth.ki_deg_per_m_s
  DEPTH_KD: depth.kd_deg_s_per_m
  PITCH_KP: pitch.kp
  PITCH_KI: pitch.ki
  PITCH_KD: pitch.kd
  HDG_KP: heading.kp
  HDG_KI: heading.ki
  HDG_KD: heading.kd
  LDC_THRESH_M: large_depth_change.threshold_m
  LDC_HYST_M: large_depth_change.hysteresis_m
  LDC_PITCH_DEG: large_depth_change.pitch_deg
  SPA_ENABLE: speed_assist.enabled
  SPA_DESC_SPD: speed_assist.descend_speed_mps
  SPA_ERR_M: speed_assist.error_m
  SPA_AFTER_S: speed_assist.after_s
  SPA_CLMB_SPD: speed_assist.climb_speed_mps
  SPA_CLMB_PLN: speed_assist.climb_planes
  SPA_CLMB_S: speed_assist.climb_after_s
  SPA_REL_PLN: speed_assist.release_planes
  WP_HIT_L: waypoints.hit_radius_lengths
  WP_CLOSE_L: waypoints.close_radius_lengths
  WP_GUIDE: waypoints.guidance
  WP_LOOKAHEAD_L: waypoints.lookahead_lengths
  WP_ILOS_GAIN: waypoints.ilos_gain
  WP_SEQ: waypoints.sequencing
  WP_TURN_R_L: waypoints.turn_radius_lengths
  MIS_END_ACT: mission_end.action
  MIS_LOIT_R_L: mission_end.loiter_radius_lengths
  NAV_MAG_VAR: navigation.magnetic_variation_deg
  NAV_DVL_SIG: navigation.dvl_sigma_mps
  NAV_WTR_SIG: navigation.water_sigma_mps
  NAV_CUR_WALK: navigation.current_walk
  NAV_FIX_GATE: navigation.fix_gate
  NAV_DRIFT: navigation.drift_fraction
  LOG_FILE_MB: log.max_file_mb
  LOG_MAX_FILES: log.max_files
  NAV_NOLOCK_SIG: navigation.no_lock_sigma_mps
  NAV_THR_DRAG: navigation.thrust_drag_n_per_mps2
  NAV_SURF_SIG: navigation.surface_speed_sigma_mps
  NAV_HDG_BIAS: navigation.heading_bias_deg
  NAV_LAUNCH_FIX: navigation.launch_fix_wait_s
  ALT_FLOOR_M: altitude.floor_m
  ALT_FLOOR_PITCH: altitude.floor_pitch_deg
  ALT_DROP_S: altitude.dropout_timeout_s
  ALT_DROP_ACT: altitude.dropout_action
  ALT_MAX_STEP: altitude.max_step_m
  ALT_SEABED_TAU: altitude.seabed_rate_tau_s
  TERR_GUIDE: terrain.guidance
  TERR_DEPTH_GRD: terrain.depth_guard_m
  TERR_RAISE_STP: terrain.raise_step_m
  TERR_RAISE_MAX: terrain.raise_max_m
  TERR_ROUGH: terrain.rough_margin
  TERR_BEAM_DEG: terrain.dvl_beam_angle_deg
  TERR_SLOPE_TAU: terrain.slope_tau_s
  TERR_MEMORY_M: terrain.memory_m
  TERR_WALL_DEG: terrain.wall_beam_deg
  TERR_WALL_M: terrain.wall_margin_m
  TERR_CLEAR_FRAC: terrain.clear_fraction
  TERR_CLIMB_FRAC: terrain.climb_fraction
  TERR_MAX_PITCH: terrain.max_pitch_deg
  TERR_PITCH_LAG: terrain.pitch_lag_s
  TERR_PITCH_RATE: terrain.pitch_rate_deg_s
  TERR_MAX_DIVE: terrain.max_dive_deg
  TERR_DIVE_FRAC: terrain.dive_fraction
  TERR_DIVE_FLOOR: terrain.dive_floor_deg
  TERR_GATE_PITCH: terrain.gate_pitch_deg
  TERR_DESC_LEAD: terrain.descent_lead
  TERR_D2P_M: terrain.depth_to_pitch_m
  TERR_SLOW_SPD: terrain.slow_speed_mps
  TERR_FAST_SPD: terrain.fast_speed_mps
  TERR_AVOID_M: terrain.avoid_clearance_m
  TERR_STOP_M: terrain.stop_range_m
  TERR_BRAKE_DEC: terrain.brake_decel_mps2
  TERR_RESUME_S: terrain.resume_after_s
  GSCH_ENABLE: gain_schedule.enabled
  GSCH_REF_SPD: gain_schedule.reference_speed_mps
  GSCH_MIN: gain_schedule.min_scale
  GSCH_MAX: gain_schedule.max_scale
  GSCH_SPD_TAU: gain_schedule.speed_tau_s
  GSCH_DEPTH_MAX: gain_schedule.depth_max_scale
  GSCH_HDG_KP_EXP: gain_schedule.heading_kp_exponent
  GSCH_HDG_KD_EXP: gain_schedule.heading_kd_exponent
  GSCH_HDG_KD_MAX: gain_schedule.heading_kd_max_scale
  AUTH_PLANE_SHR: authority.plane_share
  AUTH_TANK_RATE: authority.tank_rate_kg_s
  AUTH_BOW_LIFT: authority.bow_lift_n_per_deg_m2_s2
  AUTH_HEAVE_LIFT: authority.heave.k_lift_n_s2_m2
  AUTH_HEAVE_XFLW: authority.heave.k_cross_n_s2_m2
  LIM_DEPTH_MAX: limits.max_depth_m
  LIM_DEPTH_MIN: limits.min_depth_m
  CRUISE_SPEED: cruise_speed
  SURF_PITCH_DEG: surface.pitch_deg
  SURF_SPEED: surface.speed
  SURF_DONE_M: surface.done_depth_m
  VBS_STRATEGY: vbs.strategy
  VBS_AIR_MODE: vbs.air_mode
  VBS_REGEN_POL: vbs.regen_policy
  VBS_MIN_SIG: vbs.min_signal
  VBS_FF_DP_KPA: vbs.free_flow_dp_kpa
  VBS_SUSTAIN_KPA: vbs.sustain_kpa
  VBS_VENT_KPA: vbs.vent_above_kpa
  VBS_RHO: vbs.water_density
  VBS_REF_FORE_L: vbs.reference_water_l[0]
  VBS_REF_AFT_L: vbs.reference_water_l[1]
  VBS_MASS_LIM: vbs.mass_limit_kg
  VBS_MPD_KP: vbs.mass_pd.kp_per_kg
  VBS_MPD_KD: vbs.mass_pd.kd_s_per_kg
  VBS_DPTH_KP: vbs.depth_pid.kp_kg_per_m
  VBS_DPTH_KI: vbs.depth_pid.ki_kg_per_m_s
  VBS_DPTH_KD: vbs.depth_pid.kd_kg_s_per_m
  VBS_PTCH_KP: vbs.pitch_pid.kp_kg_per_deg
  VBS_PTCH_KI: vbs.pitch_pid.ki_kg_per_deg_s
  VBS_PTCH_KD: vbs.pitch_pid.kd_kg_s_per_deg
  VBS_CPL_FKP: vbs.coupled.fore_kp_kg_per_deg
  VBS_CPL_FKI: vbs.coupled.fore_ki_kg_per_deg_s
  VBS_CPL_AKP: vbs.coupled.aft_kp_kg_per_deg
  VBS_CPL_FILT: vbs.coupled.filter
  VBS_CPL_FC: vbs.coupled.filter_rad_s
  VBS_GATE_ENABLE: vbs.manoeuvre_gate.enabled
  VBS_GATE_ERR: vbs.manoeuvre_gate.depth_error_m
  VBS_GATE_RATE: vbs.manoeuvre_gate.closing_rate_mps
  VBS_GATE_SETTLE: vbs.manoeuvre_gate.settle_s
  VBS_TRIM_ENABLE: vbs.trim.enabled
  VBS_TRIM_RATE: vbs.trim.set_rate_kg_s
  VBS_TRIM_LEAD: vbs.trim.lead_kg
  VBS_TRIM_LIFT: vbs.trim.lift_assist
  VBS_TRIM_LIFT_S: vbs.trim.lift_after_s
  VBS_TRIM_LIFT_E: vbs.trim.lift_error_m
  VBS_TRIM_ULD: vbs.trim.unload_frac
  VBS_TRIM_ULD_R: vbs.trim.unload_release_frac
  VBS_TRIM_ULD_S: vbs.trim.unload_after_s
  VBS_TRIM_ULD_W: vbs.trim.unload_rate_mps
  VBS_TRIM_BAND: vbs.trim.band_deg
  VBS_TRIM_DBAND: vbs.trim.mass_deadband_kg
  VBS_SPD_HOLD: vbs.speed_hold.enabled
  VBS_SPD_PATH: vbs.speed_hold.path_deg
  VBS_SPD_AFTER: vbs.speed_hold.after_s
  VBS_CRY_ENABLE: vbs.carry.enabled
  VBS_CRY_MAX: vbs.carry.max_kg
  VBS_CRY_TAU: vbs.carry.tau_s
  VBS_CRY_RATE: vbs.carry.max_rate_mps
  VBS_CRY_KP: vbs.carry.kp
  VBS_CRY_KI: vbs.carry.ki_kg_per_m
  VBS_CRY_NEUTRAL: vbs.carry.from_neutral
  VBS_CRY_PREVIEW: vbs.carry.preview_min_m
  VBS_CRY_BRAKE: vbs.carry.brake_share
  VBS_CRY_LEAD: vbs.carry.lead_s
  VBS_GRD_BAND: vbs.guard.band_deg
  VBS_GRD_FC: vbs.guard.filter_rad_s
  VBS_GRD_FKP: vbs.guard.fore_kp_kg_per_deg
  VBS_GRD_FKI: vbs.guard.fore_ki_kg_per_deg_s
  VBS_GRD_AKP: vbs.guard.aft_kp_kg_per_deg
  VBS_GRD_AKI: vbs.guard.aft_ki_kg_per_deg_s
  FS_PLANT_TOUT: failsafe.plant_timeout_s
  FS_PLANT_ACT: failsafe.plant_action
  FS_SENSOR_TOUT: failsafe.sensor_timeout_s
  FS_DEPTH_GATE: failsafe.depth_gate_m
  FS_DEPTH_GATE_R: failsafe.depth_gate_rate_mps
  FS_ALT_GATE: failsafe.altitude_gate_m
  FS_ALT_GATE_R: failsafe.altitude_gate_rate_mps
  FS_SENSOR_ACT: failsafe.sensor_action
  FS_ALT_TOUT: failsafe.altimeter_timeout_s
  FS_ALT_ACT: failsafe.altimeter_action
  FS_GCS_TOUT: failsafe.gcs_timeout_s
  FS_GCS_ACT: failsafe.gcs_action
  FS_MAX_DEPTH: failsafe.max_depth_m
  FS_MIN_ALT: failsafe.min_altitude_m
  FS_MIN_ALT_LEAD: failsafe.min_altitude_lead_s
  FS_ALT_RATE_TC: failsafe.altitude_rate_tau_s
  FS_LEAK_ACT: failsafe.leak_action
  FS_LOW_BATT: failsafe.low_energy_pct
  FS_LOW_BATT_ACT: failsafe.low_energy_action
  FS_VBS_NOFLOW_S: failsafe.vbs_no_flow_s
  FS_VBS_MINFLOW: failsafe.vbs_min_flow_l_min
  FS_TANK_P_MIN: failsafe.tank_pressure_min_kpa
  FS_TANK_P_MAX: failsafe.tank_pressure_max_kpa
  FS_CHARGE_MIN: failsafe.charge_min_kpa
  FS_CHARGE_S: failsafe.charge_exhausted_s
  FS_PUMP_DEGR_S: failsafe.vbs_pump_degraded_s
  FS_VBS_ACT: failsafe.vbs_action
  FS_DLOSS_ERR: failsafe.depth_loss.error_m
  FS_DLOSS_S: failsafe.depth_loss.time_s
  FS_DLOSS_RISE: failsafe.depth_loss.rising
  FS_DLOSS_ACT: failsafe.depth_loss.action
  FS_VBS_RUN_KG: failsafe.vbs_runaway.kg
  FS_VBS_RUN_ERR: failsafe.vbs_runaway.error_m
  FS_VBS_RUN_S: failsafe.vbs_runaway.time_s
  FS_VBS_RUN_ACT: failsafe.vbs_runaway.action
  FS_NAV_SIGMA: failsafe.nav.sigma_max_m
  FS_NAV_ACT: failsafe.nav.action
  FS_NAV_RESUME: failsafe.nav.resume
  FS_NAV_FIX_SIG: failsafe.nav.fix_sigma_m
  FS_NAV_FIX_TOUT: failsafe.nav.fix_timeout_s
  FS_OVERRUNS: failsafe.overruns
  FS_OVERRUN_WIN: failsafe.overrun_window_s
  FS_OVERRUN_ACT: failsafe.overrun_action
  FS_BUS_ACT: failsafe.bus_action
  FS_BUS_E2E: failsafe.bus_e2e_errors
  FS_DEBOUNCE: failsafe.debounce_s
  FS_DROP_ENABLE: failsafe.drop_weight.enabled
  FS_DROP_AFTER: failsafe.drop_weight.no_ascent_s
  FS_DROP_ASCENT: failsafe.drop_weight.min_ascent_m
  SR_HEARTBEAT: mavlink.rates_hz.heartbeat
  SR_SYS_STATUS: mavlink.rates_hz.sys_status
  SR_ATTITUDE: mavlink.rates_hz.attitude
  SR_LOCAL_POS: mavlink.rates_hz.local_position_ned
  SR_GLOBAL_POS: mavlink.rates_hz.global_position_int
  SR_VFR_HUD: mavlink.rates_hz.vfr_hud
  SR_PRESSURE: mavlink.rates_hz.scaled_pressure
  SR_DISTANCE: mavlink.rates_hz.distance_sensor
  SR_BATTERY: mavlink.rates_hz.battery_status
  SR_SERVO_OUT: mavlink.rates_hz.servo_output_raw
  SR_VBS: mavlink.rates_hz.vbs
  SR_MISSION_CUR: mavlink.rates_hz.mission_current
  SR_EST_STATUS: mavlink.rates_hz.estimator_status
# Keys of autopilot.yaml that are not parameters, and why: structure fixed at start, not a tuning.
not_parameters:
  log.ring_kb: "the log's buffer is allocated at start"
  tick_hz: "the executive's base rate: the task table is built from it at start"
  tasks: "the static task table (rates, budgets, priorities) is fixed at start"
  navigation.start_north_m: "the launch point: the estimate starts there, at start"
  navigation.start_east_m: "the launch point: the estimate starts there, at start"
  navigation.start_sigma_m: "the launch point's uncertainty, taken at start"
  navigation.current_sigma_mps: "the current's initial uncertainty, taken at start"
  fins.fore: "wiring: which bus fins are the bow planes"
  fins.aft_1: "wiring: the first X diagonal"
  fins.aft_2: "wiring: the second X diagonal"
  mavlink.endpoint: "the link itself: changing it would cut the ground station off"
  mavlink.system_id: "identity on the link, fixed for the session"
  mavlink.component_id: "identity on the link, fixed for the session"
  mavlink.gcs_system_ids: "who may command: not settable over the link it protects"
  mavlink.origin_lat_deg: "the NED origin: changing it in flight would move every mission item"
  mavlink.origin_lon_deg: "the NED origin: changing it in flight would move every mission item"
  mavlink.max_sends_per_tick: "the link task's own budget, fixed at start"
  mavlink.max_msgs_per_s: "the link's bandwidth, fixed at start"
  mavlink.max_receives_per_tick: "the link task's own budget, fixed at start"
  mavlink.mission_timeout_s: "protocol timing, fixed at start"
  mavlink.max_param_sets_per_s: "the parameter protocol's own limit: not settable through it"
  mavlink.param_save_period_s: "the parameter protocol's own limit: not settable through it"
  mavlink.signing_key_file: "the signing key is never set over the link"
  mavlink.signing_state_file: "signing's own state: not settable over the link it protects"
  mavlink.signing_save_period_s: "signing's own state: not settable over the link it protects"
