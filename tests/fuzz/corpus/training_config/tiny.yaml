# safedock training config (safedock train --config FILE)
# scenario: FILE      (default: the seed's scenario, `safedock config`)
observation: full   # full: state, e, e_dot, t/T (37); seed: state (18)
violation_test: sampled   # funnel off: sampled (the seed's: |e_i| > 1/phi at the samples) or continuous (|e| = 1/phi, any time)
iterations: 1
num_environments: 1
steps_per_environment: 60
evaluate_every: 0
evaluation_episodes: 1
checkpoint_every: 10
seed: 0
gamma: 0.9
lambda: 1.0
hidden: [2]
activation: tanh
normalize_observations: false
num_epochs: 1
minibatch_size: 30
learning_rate: 1.0e-04
max_grad_norm: 0.0
kl_target: 0.01
kl_coeff: 0.1   # initial; adapted x1.5 / x0.5
clip_param: 0.3
vf_clip_param: 10.0
vf_loss_coeff: 1.0
entropy_coeff: 0.0
standardize_advantages: true
