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
