# One star-tracker sample (sensors/star_tracker): three stars, their catalogue directions in
# ECI and their measured directions in BODY (report eqs. 9-11).
Header header               # stamp of the sample; frame_id "star_tracker"
bool valid                  # usable: not blinded by the Sun, the Earth or a blackout
bool sun_in_fov             # Sun within the exclusion half-angle of the boresight
bool earth_in_fov           # Earth limb exclusion active and the Earth too close
geometry_msgs/Vector3[3] v_N   # catalogue star directions, ECI, unit [-]
geometry_msgs/Vector3[3] s_B   # measured star directions, BODY, unit [-]
