# The mission recorder's progress (adcs/recorder_status, latched), published every
# mission/record_window_ticks / 4 truth ticks written, at the final tick and when its state
# changes. The truth runs at most mission/record_window_ticks ahead of `recorded_through`
# and aborts the mission when the recorder fails. The bag ends with one of these (CLOSED or
# FAILED): what it holds, per topic.
uint8 RECORDING = 0
uint8 FAILED = 1             # writing failed (disk full, I/O error): reason says why; the bag was closed
uint8 CLOSED = 2             # the bag was closed normally

Header header                # sim time of tick recorded_through (the epoch before the first)
uint8 state                  # one of the constants above
int64 recorded_through       # every truth tick 0..recorded_through is in the bag (state and applied command); -1: none
int64 final_tick             # the run's last tick (mission duration / control period)
string bag                   # the bag file (absolute path)
string reason                # FAILED: why, naming the bag; else ""
uint64 messages_written      # messages in the bag so far
uint64 messages_refused      # messages refused: not from the topic's configured publisher (never in the bag)
# Per topic (same order in every array):
string[] topics              # full topic names
uint64[] written             # messages of the topic in the bag
uint64[] refused             # refused messages of the topic (other publishers)
uint64[] ticks_missing       # per-tick topics: ticks skipped between two that arrived (never published, or lost)
