funnel: {enabled: false}
policy: {period: 0.5}
horizon: 30.0
reference: planned.yaml
actuators: {input_limit: 2}
measurement_noise: {y_sigma: 0.001, y_dot_sigma: 0.0005, period: 0.05}
log_period: 0
