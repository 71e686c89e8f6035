# Output of the estimator (fsw/attitude).
uint8 SOURCE_NONE = 0              # no attitude yet (only rates)
uint8 SOURCE_STAR_TRACKER = 1      # Wahba solution of this tick's star-tracker sample
uint8 SOURCE_GYRO_PROPAGATION = 2  # last star fix propagated with the gyro

Header header               # stamp of the sensor samples used; frame_id "eci"
bool attitude_valid         # false until the first star fix
uint8 source                # one of SOURCE_*
float64[9] A_BN             # estimated DCM, ECI -> BODY, row-major [-] (identity if invalid)
geometry_msgs/Quaternion orientation   # orientation of body_est in eci (Hamilton), = A_BN^T
geometry_msgs/Vector3 omega_BN_B       # observer rate estimate, BODY [rad/s]
geometry_msgs/Vector3 omega_gyro_B     # raw gyro sample of this tick, BODY [rad/s]
geometry_msgs/Vector3 disturbance_B    # observer disturbance-torque estimate, BODY [N m]
float64 time_since_fix      # since the last valid star fix [s] (-1 before any)
geometry_msgs/Vector3 gyro_bias_B      # estimated gyro bias, BODY [rad/s] (mekf; zero for wahba)
float64[9] attitude_covariance         # attitude-error covariance, BODY, row-major [rad^2] (mekf; zeros for wahba)
geometry_msgs/Vector3 torque_residual_B  # momentum residual: the torque the on-board model does not explain, BODY [N m] (fault detection)
float64 torque_residual_bound          # bound of the residual's model error (inertia and torque uncertainty) [N m]
