# Reaction-wheel tachometer reading (sensors/wheels).
Header header
float64[] h_rw              # wheel momenta along their spin axes; one per configured wheel [N m s]
