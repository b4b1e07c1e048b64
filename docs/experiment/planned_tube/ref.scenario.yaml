# Written by `safedock plan` beside its reference: certified on [0, 30] s: smallest slack 0.020002 m at t = 16.44 s
# safedock docking scenario. Every key is optional (left out: the seed paper's value).
funnel:  # funnel controller
  enabled: true  # true: funnel-guarded loop; false: pure RL, u = u_RL
  phi:  # funnel function: |e(t)| < 1/phi(t), e = y - y_ref (m, rad)
    type: profile  # constant: phi = value; exponential: 1/phi = (r0 - r_inf) exp(-c t) + r_inf; profile: C2 through knots
    value: 2.5464790894703255  # constant: phi [1/(m, rad)], > 0 (the seed: 8/pi)
    r0: 0.5  # exponential: funnel radius at t = 0 [m, rad], >= r_inf
    r_inf: 0.1  # exponential: funnel radius as t -> inf [m, rad], > 0
    c: 0.1  # exponential: decay rate of the radius [1/s], >= 0
    times: [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0, 17.0, 18.0, 19.0, 20.0, 21.0, 22.0, 23.0, 24.0, 25.0, 26.0, 27.0, 28.0, 29.0, 30.0]  # profile: knot times [s], increasing
    values: [6.455239474216638, 6.583567785201535, 6.799933879498814, 7.118209819408839, 7.55022104568434, 8.119896204188072, 8.860679744917189, 9.65754948554931, 10.56542669552656, 11.731349292561218, 13.217223495977992, 15.06560475029571, 17.240259511460717, 19.52330407545305, 21.45216582729562, 22.495810846128705, 22.601252587194118, 22.601252587194118, 22.429295883395078, 21.36208593250316, 19.85009772181697, 18.072794334729892, 16.25238897333386, 15.540913573227492, 15.91615037480037, 16.134952537412985, 16.230701945274056, 16.246564443543516, 16.246564443543516, 16.246208315789065, 16.22011536779438]  # profile: phi at the knots [1/(m, rad)], > 0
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
horizon: 30.0  # episode length T [s], > 0
reference: "ref.yaml"  # y_ref: paper (the seed's) or a planned reference file (relative to this file)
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
plant:  # the simulated plant (docs/model.md); the controllers' models keep the seed's values
  body_mass: 300.0  # [kg], > 0
  body_length: 1.0  # box edge along x_B [m], > 0
  body_width: 0.5  # box edge along y_B [m], > 0
  body_height: 0.5  # box edge along z_B [m], > 0
  link1_mass: 1.0  # [kg], > 0
  link2_mass: 1.0  # [kg], > 0
  link_radius: 0.1  # both links [m], > 0
  link1_length: 1.0  # [m], > 0
  link2_length: 1.0  # [m], > 0
  shoulder: [0.4, 0.0, 0.25]  # shoulder joint from the body's centre of mass, in B [m]
actuators:  # the plant input as the actuators deliver it
  input_limit: 0.0  # 0: unsaturated (the seed's); k > 0: each input clipped to k times its RL bound
measurement_noise:  # Gaussian, held for a sensor period, on what the filter and the policy read
  y_sigma: 0.0  # on y [m, rad], >= 0 (0: exact)
  y_dot_sigma: 0.0  # on y_dot [m/s, rad/s], >= 0
  period: 0.05  # sensor period [s], > 0
