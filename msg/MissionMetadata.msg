# What a recorded mission was (adcs/metadata, latched; written into every bag by
# mission_recorder), so the analysis reads it instead of re-deriving constants.
Header header               # the mission epoch (tick 0)
string software_version     # package version and git commit
string epoch_utc            # mission/epoch_utc
float64 control_period      # [s]
float64 duration            # simulated time of the run [s]
float64 orbit_period        # [s]
uint64 seed                 # mission/seed
string actuators            # jets | wheels_and_jets
float64 wheel_max_momentum  # [N m s]
float64 jet_thrust          # [N]
string plant_config_yaml    # the plant's view of the configuration, flattened key: value lines
string onboard_config_yaml  # the flight software's view, likewise
