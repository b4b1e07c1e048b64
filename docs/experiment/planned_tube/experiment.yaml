# safedock training config (safedock train --config FILE)
scenario: ref.scenario.yaml
observation: full   # full: state, e, e_dot, t/T (37); seed: state (18)
violation_test: sampled   # funnel off: sampled (the seed's: |e_i| > 1/phi at the samples) or continuous (|e| = 1/phi, any time)
iterations: 150
num_environments: 67
steps_per_environment: 60
evaluate_every: 10
evaluation_episodes: 100
checkpoint_every: 10
seed: 0
gamma: 0.9
lambda: 1.0
hidden: [256, 256]
activation: tanh
normalize_observations: false
num_epochs: 30
minibatch_size: 128
learning_rate: 1.0e-04
max_grad_norm: 0.0
kl_target: 0.01
kl_coeff: 0.1   # initial; adapted x1.5 / x0.5
clip_param: 0.3
vf_clip_param: 10.0
vf_loss_coeff: 1.0
entropy_coeff: 0.0
standardize_advantages: true
seeds: 0
