# State of the mission (sim/mission_status, latched), published by truth_dynamics when the
# ticking starts and when it ends. adcs_launch ends the launch on COMPLETE or ABORTED and
# exits with the mission's status.
uint8 WAITING = 0           # waiting for the graph (adcs/ready)
uint8 RUNNING = 1
uint8 COMPLETE = 2          # every tick of the configured duration simulated
uint8 ABORTED = 3           # stopped early; reason says why

Header header               # sim time of the last tick
uint8 state                 # one of the constants above
string reason               # one line
uint64 ticks_done           # ticks integrated
uint64 ticks_total          # ticks of the configured duration
uint64 commands_held        # ticks whose command did not arrive within the timeout (last one held)
uint64 commands_rejected    # malformed, off-grid, stale or repeated commands refused
uint64 commands_untrusted   # commands from a publisher other than the allocator, ignored
uint64 commands_late        # realtime_factor > 0: commands that came after their paced tick
float64 realtime_factor     # sim seconds per wall second over the run
float64 jitter_p50_us       # realtime_factor > 0: tick start delay after its paced wall time, median [us]
float64 jitter_p99_us       # ... 99th percentile [us]
float64 jitter_max_us       # ... largest [us]
uint64 ticks_started_late   # ticks that started more than mission/pacing_jitter_limit_us late
bool degraded               # paced run outside its limits (jitter p99 or late commands)
string degraded_reason      # why, one line ("" when not degraded)
bool recorded               # the mission recorder takes part in the lockstep (record:=true)
uint64 ticks_recorded       # recorded: truth ticks the bag holds (from tick 0, no gap)
float64 record_wait_s       # recorded: wall time the truth waited for the recorder [s]
