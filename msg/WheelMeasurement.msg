# Reaction-wheel tachometer reading (sensors/wheels).
Header header
float64[4] h_rw             # wheel momenta along their spin axes [N m s]
