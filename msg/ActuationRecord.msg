# A record of one tick's actuation: the hardware command (ActuatorCommand's fields) with the
# torque and the propellant it comes with. Two records, one type:
#   fsw/allocation       the allocator's record: what the allocator expects (the torque it
#                        believes the command delivers, from the on-board geometry)
#   sim/applied_command  the truth's record: what the plant applied (faults and the latch
#                        valve included, torques from the true geometry)
Header header               # stamp of the tick t_k; frame_id "body"
bool[] jet_on               # jet j+1 open during the tick; one per configured jet [-]
float64[] h_dot_rw          # wheel momentum rates (wheel torques) about their spin axes; one per configured wheel [N m]
bool latch_valve_open       # the propulsion latch valve upstream of every jet; false: closed, no jet fires (a stuck-open one included)
geometry_msgs/Vector3 jet_torque_B        # torque of the open jets about the CoM, BODY [N m]
geometry_msgs/Vector3 delivered_torque_B  # T_p = T_jets - A h_dot - w x A h, BODY [N m]
float64 propellant_rate     # open jets x F / (Isp g0) [kg/s]
