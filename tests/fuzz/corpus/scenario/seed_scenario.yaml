# safedock docking scenario. Every key is optional (left out: the seed paper's value).
funnel:  # funnel controller
  enabled: true  # true: funnel-guarded loop; false: pure RL, u = u_RL
  phi:  # funnel function: |e(t)| < 1/phi(t), e = y - y_ref (m, rad)
    type: constant  # constant: phi = value; exponential: 1/phi = (r0 - r_inf) exp(-c t) + r_inf
    value: 2.5464790894703255  # constant: phi [1/(m, rad)], > 0 (the seed: 8/pi)
    r0: 0.5  # exponential: funnel radius at t = 0 [m, rad], >= r_inf
    r_inf: 0.1  # exponential: funnel radius as t -> inf [m, rad], > 0
    c: 0.1  # exponential: decay rate of the radius [1/s], >= 0
safety_filter:  # what guards u_RL when funnel.enabled (docs/control.md)
  kind: dwell_time_funnel  # dwell_time_funnel (the seed's) | funnel (always on) | cbf (control barrier function) | none
  cbf:  # exponential CBF: h'' + k1 h' + k0 h >= 0 on h = (1 - margin)^2 - phi^2 |e|^2
    k0: 1.0  # [1/s^2], > 0 (poles p1, p2: k0 = p1 p2)
    k1: 2.0  # [1/s], > 0 (k1 = p1 + p2)
    margin: 0.05  # keeps |e| <= (1 - margin)/phi, in [0, 1)
activation:  # dwell-time activation of the funnel controller
  lambda: 0.8  # activation threshold on |e2|, in (0, 1)
  dwell_time: 1.0  # dwell time t_d of the activation [s], > 0
policy:  # sampled RL policy
  period: 1.0  # sampling period Delta h of the RL policy [s], > 0
  action_lower: [-0.75, -0.75, -0.75, -0.75, -0.75, -0.75, -0.15, -0.15, -0.15]  # lower bounds of u_RL: 6 body, 3 joint inputs (plant input units)
  action_upper: [0.75, 0.75, 0.75, 0.75, 0.75, 0.75, 0.15, 0.15, 0.15]  # upper bounds of u_RL, >= action_lower
horizon: 60.0  # episode length T [s], > 0
reference: paper  # y_ref: paper (the seed's) or a planned reference file
initial_state: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]  # q = (x, y, z [m], phi, theta, psi, theta1, psi1, theta2 [rad]), then qdot [m/s, rad/s]
integrator:  # integration method and tolerances
  scheme: dopri5  # cvode-bdf | cvode-adams | arkode-erk | rk4 | dopri5
  rtol: 1.0e-06  # relative tolerance (adaptive schemes), > 0
  atol: 1.0e-08  # absolute tolerance (adaptive schemes), > 0
  max_step: 0.05  # largest step [s] (adaptive schemes); 0 = no limit
  min_step: 1.0e-12  # smallest step [s] (adaptive schemes), >= 0
  fixed_step: 0.001  # step of rk4 [s], > 0
  witness_tolerance: 1.0e-10  # width of rk4's bracket of a witness crossing [s], > 0
log_period: 0.1  # trajectory CSV sample period [s], >= 0 (0: no trajectory log, for training)
