# Disturbance torques acting on the truth at header.stamp (sim/disturbances), each one
# separately, about the CoM in BODY axes.
Header header
geometry_msgs/Vector3 gravity_gradient   # [N m], BODY
geometry_msgs/Vector3 drag               # [N m], BODY
geometry_msgs/Vector3 magnetic           # [N m], BODY
geometry_msgs/Vector3 srp                # solar radiation pressure [N m], BODY
geometry_msgs/Vector3 total              # sum of the torques enabled in the truth [N m], BODY
float64 density             # atmospheric density [kg/m^3]
geometry_msgs/Vector3 gust_N             # gust velocity, ECI [m/s]
