# Flight-software torque allocation and the reaction-wheel desaturation law (report section
# 6.2, eqs. 14-16, DECISIONS "Actuators"). When and how long to desaturate (pericenter,
# high momentum) is the mode machine's: config/control.yaml, control/modes.
allocation:
  # [s] time constant tau_d of the desaturation law h_dot = -h / tau_d (each wheel rate then
  # clamped to its torque limit); DECISIONS "Actuators".
  desaturation_tau_s: 5.0
