# Output of the mode manager (fsw/torque_command).
uint8 ACTUATORS_JETS = 0
uint8 ACTUATORS_WHEELS_AND_JETS = 1
uint8 TARGET_NONE = 0
uint8 TARGET_SUN = 1
uint8 TARGET_LVLH = 2

Header header               # stamp of the attitude estimate it was computed from
uint8 mode                  # ModeStatus.MODE_*
geometry_msgs/Vector3 torque_B   # commanded control torque T_c, BODY [N m]
uint8 actuators             # ACTUATORS_*: who delivers T_c this tick
bool desaturate             # wheels dump momentum, jets compensate
uint8 target                # TARGET_*
float64[9] A_TN             # target attitude, ECI -> TARGET, row-major [-]
float64 error_angle         # estimated error angle to the target [rad] (NaN without target)
bool sunlit                 # on-board eclipse state
bool pericenter_crossed     # a pericenter passage since the previous tick
