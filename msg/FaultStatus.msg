# The flight software's fault verdicts after one tick (fsw/faults, from the estimator node's
# FaultStage, the one owner of fault detection; the mode manager and the allocator read it).
# Latched: a verdict once given stays true.
Header header                  # stamp of the tick t_k
bool jet_fault_detected        # the momentum residual above threshold + bound for persistence_s
bool jet_fault_pending         # detected, not yet isolated
bool[] jet_stuck_open          # jet j+1 isolated as stuck open; one per configured jet
bool[] jet_stuck_closed        # jet j+1 isolated as stuck closed; one per configured jet
bool jet_fault_not_isolated    # a jet fault no hypothesis isolated: the latch valve must close
bool[] wheel_failed            # wheel i+1 declared failed; one per configured wheel
float64 residual               # |momentum residual|, BODY [N m]
float64 residual_bound         # its model-error bound [N m]
float64 threshold              # the stuck-jet threshold (the test: residual > threshold + bound) [N m]
FaultDeclaration[] declared    # the verdicts new this tick, in the order they are applied
