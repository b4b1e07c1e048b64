# The learning layer. learning/nn/ and learning/rl/ use only Eigen and the standard library.
safedock_object_library(safedock_learning
  nn/dense.cc
  nn/mlp.cc
  nn/adam.cc
  nn/text_io.cc
  nn/diagonal_gaussian.cc
  rl/gae.cc
  rl/running_mean_std.cc
  rl/ppo_loss.cc
  rl/ppo_update.cc)
