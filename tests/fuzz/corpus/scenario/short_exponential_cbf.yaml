funnel:
  enabled: true
  phi: {type: exponential, r0: 0.5, r_inf: 0.1, c: 0.1}
safety_filter:
  kind: cbf
  cbf: {k0: 1.0, k1: 2.0, margin: 0.05}
horizon: 10
integrator: {scheme: rk4, fixed_step: 0.01}
initial_state: [0, 0, 0, 0, 0, 0, 0.1, 0.1, -0.1, 0, 0, 0, 0, 0, 0, 0, 0, 0]
