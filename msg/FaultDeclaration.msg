# One fault verdict of the flight software (FaultStatus.declared): which unit, which kind, when.
uint8 KIND_JET_STUCK_OPEN = 0
uint8 KIND_JET_STUCK_CLOSED = 1
uint8 KIND_JET_NOT_ISOLATED = 2   # a jet fault no hypothesis isolated: the latch valve closes
uint8 KIND_WHEEL_FAILED = 3

uint8 kind                  # KIND_*
uint8 unit                  # jet or wheel number 1..4 (0: not isolated)
float64 t                   # sim time of the tick it was declared [s]
float64 residual            # |momentum residual| then (jet faults; 0 otherwise) [N m]
string text                 # what was found, one line
