# The hardware command (actuators/command): what the allocator tells the jets, the wheels
# and the latch valve to do over one tick, and nothing the hardware does not use. The truth
# holds it over the tick. The allocator's own record of it, with the torque it expects, is
# fsw/allocation; the truth's record of what it applied is sim/applied_command (both
# ActuationRecord).
Header header               # stamp of the tick t_k the command holds from; frame_id "body"
bool[] jet_on               # jet j+1 open during the tick; one per configured jet [-]
float64[] h_dot_rw          # commanded wheel momentum rates (wheel torques) about their spin axes; one per configured wheel [N m]
bool latch_valve_open       # the propulsion latch valve upstream of every jet; false: closed, no jet fires (a stuck-open one included)
