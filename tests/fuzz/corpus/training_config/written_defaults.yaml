# safedock training config (safedock train --config FILE); every key is optional
scenario: ""                   # docking scenario YAML file, relative to this file ("": the paper's built-in scenario, `safedock config` prints its format; log_period is set to 0 for training)
observation: full              # what the policy sees: full (state, e, e_dot, t/T: 37; ours) or seed (the plant state: 18, the paper's); full or seed
violation_test: sampled        # funnel off: sampled (the paper's: some |e_i| > 1/phi at a sample) or continuous (|e| = 1/phi, any time); sampled or continuous
iterations: 500                # PPO iterations of the run (the paper's figures run to about 500); 1 <= iterations <= 10000000
num_environments: 67           # environments stepped together, one rollout each per iteration (67 x 60 = 4020 samples: RLlib's train batch of 4000 rounded up to whole 60-step episodes); 1 <= num_environments <= 10000
steps_per_environment: 60      # steps of each environment per iteration [steps]; 1 <= steps_per_environment <= 1000000
evaluate_every: 10             # between evaluations (0: only before and after training; ours) [iterations]; evaluate_every >= 0
evaluation_episodes: 100       # episodes per evaluation (ours: the evaluations the figures plot); 1 <= evaluation_episodes <= 100000
checkpoint_every: 10           # between kept checkpoints; the last is always written (ours) [iterations]; checkpoint_every >= 1
seed: 0                        # RNG seed of the networks, rollouts, shuffling and evaluations (ours)
gamma: 0.9                     # discount (the paper's); 0 <= gamma <= 1
lambda: 1.0                    # GAE lambda (RLlib's); 0 <= lambda <= 1
hidden: [256, 256]             # hidden layer widths of each network, policy and value apart (RLlib's fcnet_hiddens) [neurons]; 1 to 16 layer widths, each 1 <= hidden <= 4096
activation: tanh               # hidden activation (RLlib's fcnet_activation); tanh or relu
normalize_observations: false  # running mean/std filter of the observations (RLlib's MeanStdFilter; off: its NoFilter)
num_epochs: 30                 # SGD passes over each batch (RLlib's num_sgd_iter); 1 <= num_epochs <= 10000
minibatch_size: 128            # samples per SGD step (the paper's "batch size 128") [samples]; 1 <= minibatch_size <= 1000000
learning_rate: 1.0e-04         # Adam's, both networks (the paper's); 0 <= learning_rate < inf
max_grad_norm: 0.0             # global-norm gradient clip per network, 0: off (RLlib's grad_clip: None); 0 <= max_grad_norm < inf
kl_target: 0.01                # target of the adaptive KL coefficient (RLlib's); 0 < kl_target < inf
kl_coeff: 0.1                  # initial KL coefficient, adapted x1.5 / x0.5 after every update (the paper's); 0 <= kl_coeff < inf
clip_param: 0.3                # eps of the ratio clip [1 - eps, 1 + eps] (RLlib's); 0 <= clip_param < inf
vf_clip_param: 10.0            # cap on the squared value error (RLlib's); vf_clip_param > 0
vf_loss_coeff: 1.0             # weight of the value loss (RLlib's); 0 <= vf_loss_coeff < inf
entropy_coeff: 0.0             # weight of the entropy bonus (RLlib's); 0 <= entropy_coeff < inf
standardize_advantages: true   # advantages -> (A - mean) / max(std, 1e-8) over the batch (RLlib's)
