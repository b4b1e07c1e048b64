# One executable per learning/nn header.
safedock_add_test(nn_activation_test activation_test.cc)
safedock_add_test(nn_dense_test dense_test.cc)
safedock_add_test(nn_mlp_test mlp_test.cc)
safedock_add_test(nn_adam_test adam_test.cc)
safedock_add_test(nn_diagonal_gaussian_test diagonal_gaussian_test.cc)
safedock_add_test(rl_gae_test gae_test.cc)
safedock_add_test(rl_running_mean_std_test running_mean_std_test.cc)
safedock_add_test(rl_ppo_loss_test ppo_loss_test.cc)
