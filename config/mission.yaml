# Mission scenario: epoch, clock, initial conditions (docs/model.md "Epoch, time, Earth rotation, Sun", "Control").
mission:
  epoch_utc: "2024-09-22T12:44:00"     # t0, the 2024 September equinox (UTC); ROS time = 1727009040 + t
  control_period_s: 0.1                # one lockstep tick (10 Hz) [s]
  physics_substeps: 2                  # RK4 steps of the truth dynamics per tick (2: |H| kept to 1e-10 over 600 s)
  seed: 1                              # run seed: every random source derives its stream from it
  duration_s: 0                        # simulated time [s]; 0: the default length below
  default_duration:                    # the report's scenario: detumbling, then two orbits
    detumble_s: 2560.0                 # detumbling allowance [s] (control/modes: 2500 s coarse + 60 s fine)
    orbits: 2.0                        # orbit periods after it [-]
  initial_rate_deg_s: [12.0, -9.0, -11.0]           # omega_BN_B(t0) [deg/s]
  initial_attitude_A_BN: [1, 0, 0, 0, 1, 0, 0, 0, 1] # A_BN(t0), row-major
  initial_wheel_momentum_nms: [0.0, 0.0, 0.0, 0.0]   # h_rw(t0) [N m s]
  realtime_factor: 0.0                 # 0: lockstep as fast as the graph allows; r > 0: paced to r x wall clock
  command_timeout_s: 5.0               # wall-clock wait for the tick's actuator command before holding the last one [s]
  fsw_lost_timeout_s: 6.0              # abort the mission after this long without an accepted actuator command (held ones go on): the flight software is lost, its host, processes or link; 0: never [wall s]
  pacing_jitter_limit_us: 200.0        # realtime_factor > 0: a tick starting later than this after its paced wall time is late; a p99 above it marks the run degraded [us]
  pacing_late_command_limit: 0         # realtime_factor > 0: more commands than this after their paced tick mark the run degraded
  pacing_spin_us: 100000.0             # realtime_factor > 0: sleep until this long before a tick is due, then spin on the clock; 100 ms: a 10 Hz tick at realtime_factor 1 never sleeps (one core busy while paced; a wake-up from sleep can be ms late on this VM, docs/results.md "Speed") [us]
  record_window_ticks: 2000            # recorded runs: the truth runs at most this many ticks ahead of what the bag holds, so nothing queued for the recorder is ever dropped (at most 5000, half the graph's message queues) [ticks]
  record_timeout_s: 30.0               # recorded runs: abort when the recorder writes nothing for this long while the truth waits for it [wall s]
  # Injected hardware faults (beyond the report; include/cubesat_adcs/core/faults/faults.h),
  # one string each: "<kind> [unit=N] start=S [duration=D] [bias_deg_s=x,y,z]" with kind
  # jet_stuck_off | jet_stuck_on | wheel_failed (unit 1..4) | star_tracker_blackout |
  # gyro_bias_step; times in sim seconds, no duration: to the end. More at run time through
  # the sim/inject_fault service.
  faults: []
