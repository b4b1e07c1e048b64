# The learning layer. learning/nn/ uses only Eigen and the standard library;
# learning/rl/ adds common/ and the learning/env interfaces; learning/env/ runs
# environments over diagrams, learning/envs/ holds the concrete tasks (Pendulum-v1,
# docking) and learning/docking/ the docking training runs.
safedock_object_library(safedock_learning
  nn/dense.cc
  nn/mlp.cc
  nn/adam.cc
  nn/text_io.cc
  nn/diagonal_gaussian.cc
  rl/gae.cc
  rl/running_mean_std.cc
  rl/checkpoint.cc
  rl/ppo_loss.cc
  rl/ppo_update.cc
  rl/actor_critic.cc
  rl/rollout_collector.cc
  rl/ppo_trainer.cc
  env/diagram_environment.cc
  env/vector_environment.cc
  envs/pendulum_environment.cc
  envs/docking_environment.cc
  docking/docking_training_config.cc
  docking/docking_training.cc)
