# Output of the allocator (actuators/command), held by the truth over one tick.
Header header               # stamp of the torque command (tick t_k)
bool[4] jet_on              # jet j+1 open during the tick
float64[4] h_dot_rw         # commanded wheel momentum rates (wheel torques) [N m]
geometry_msgs/Vector3 jet_torque_B        # torque of the open jets, BODY [N m]
geometry_msgs/Vector3 delivered_torque_B  # T_p = T_jets - A h_dot - w x A h, BODY [N m]
float64 propellant_rate     # open jets x F / (Isp g0) [kg/s]
bool latch_valve_open       # the propulsion latch valve upstream of every jet; false: closed, no jet fires (a stuck-open one included)
