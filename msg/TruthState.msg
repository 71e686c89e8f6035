# Truth state of the simulated spacecraft at header.stamp (sim/state). Simulator side only:
# flight-software nodes never subscribe to it.
Header header               # stamp = epoch (1727009040 s UNIX) + sim time; frame_id "eci"
uint64 tick                 # lockstep tick index k, t = k * control_period
float64[9] A_BN             # attitude DCM, ECI -> BODY components, row-major [-]
geometry_msgs/Vector3 omega_BN_B   # body rate w.r.t. ECI, BODY axes [rad/s]
float64[] h_rw              # reaction-wheel momenta along their spin axes; one per configured wheel [N m s]
float64 propellant_used     # propellant burnt since t0 [kg]
geometry_msgs/Point r_N     # spacecraft position, ECI [m]
geometry_msgs/Vector3 v_N   # spacecraft velocity, ECI [m/s]
float64 true_anomaly        # [rad], 0..2 pi
geometry_msgs/Vector3 sun_dir_N    # unit vector to the Sun, ECI [-]
float64 lit_fraction        # 0 umbra .. 1 full sunlight [-]
geometry_msgs/Vector3 b_N   # geomagnetic field, ECI [T]
float64 gmst                # Greenwich mean sidereal time [rad] (ECEF = R3(gmst) ECI)
geometry_msgs/Vector3 H_N   # total angular momentum, body + wheels, ECI [N m s]
bool star_tracker_blackout  # injected fault active this tick: no valid star-tracker output
geometry_msgs/Vector3 gyro_bias_fault_B  # injected gyro bias step active this tick, BODY [rad/s]
