# Flight-software torque allocation and reaction-wheel desaturation (report section 6.2,
# eqs. 14-16, DECISIONS "Actuators").
allocation:
  # [s] time constant tau_d of the desaturation law h_dot = -h / tau_d (each wheel rate then
  # clamped to its torque limit); DECISIONS "Actuators".
  desaturation_tau_s: 5.0
  # [s] length of one desaturation window; report section 9 (5 s at every pericenter),
  # DECISIONS "Actuators".
  desaturation_duration_s: 5.0
  # [-] a desaturation also starts when any |h_i| exceeds this fraction of the wheel's
  # momentum limit (beyond the report); DECISIONS "Actuators" (80 %).
  desaturation_momentum_fraction: 0.8
  # [bool] desaturate at every pericenter passage (true anomaly crossing 0), as the report
  # does; report section 9, DECISIONS "Actuators".
  desaturate_at_pericenter: true
  # [bool] desaturate whenever any |h_i| > desaturation_momentum_fraction * h_max (beyond the
  # report); DECISIONS "Actuators".
  desaturate_on_high_momentum: true
