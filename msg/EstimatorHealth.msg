# Health of the estimator after a tick (fsw/estimator_health): the MEKF's consistency test of
# the star-tracker samples, its counters since the start, and where the attitude came from.
# The MEKF's numbers are zero for the Wahba estimator.
uint8 TYPE_WAHBA = 0
uint8 TYPE_MEKF = 1

Header header                # stamp of the tick's sensor samples (as fsw/attitude); frame_id "eci"
uint8 estimator_type         # one of TYPE_*
uint8 source                 # where the attitude came from: AttitudeEstimate SOURCE_*
bool star_sample_tested      # this tick's star-tracker sample went through the NIS gate
float64 nis                  # normalized innovation squared of the latest tested sample, 6 residuals [-] (0 before one)
float64 nis_threshold        # the gate: a sample with nis above it is rejected [-] (chi-square, 6 dof)
float64 window_mean_nis      # mean NIS of the accepted samples in the bias-change detector's window [-]
float64 window_mean_bound    # its bound: a bias change above it once the window is full [-]
uint32 window_fill           # samples in that window [-]
uint64 accepted_samples      # star samples the MEKF took, since the start
uint64 rejected_samples      # star samples its gate refused, since the start
uint64 bias_change_events    # gyro-bias changes detected, since the start
uint64 rejected_fixes        # valid samples whose geometry Wahba refused, since the start
