# One executable per learning/nn header.
safedock_add_test(nn_activation_test activation_test.cc)
safedock_add_test(nn_dense_kernels_test dense_kernels_test.cc)
safedock_add_test(nn_dense_test dense_test.cc)
safedock_add_test(nn_mlp_test mlp_test.cc)
safedock_add_test(nn_adam_test adam_test.cc)
safedock_add_test(nn_diagonal_gaussian_test diagonal_gaussian_test.cc)
safedock_add_test(rl_gae_test gae_test.cc)
safedock_add_test(rl_running_mean_std_test running_mean_std_test.cc)
safedock_add_test(rl_ppo_loss_test ppo_loss_test.cc)
safedock_add_test(rl_ppo_update_test ppo_update_test.cc)
safedock_add_test(rl_checkpoint_test checkpoint_test.cc)
safedock_add_test(rl_environment_test environment_test.cc)
safedock_add_test(rl_sharded_rollout_collector_test sharded_rollout_collector_test.cc)
safedock_add_test(rl_ppo_trainer_test ppo_trainer_test.cc)
safedock_add_test(rl_docking_environment_test docking_environment_test.cc)
safedock_add_test(rl_docking_environment_outcomes_test docking_environment_outcomes_test.cc)
safedock_add_test(rl_docking_episode_driver_test docking_episode_driver_test.cc)
safedock_add_test(rl_seed_claims_test seed_claims_test.cc)
safedock_add_test(rl_tube_claims_test tube_claims_test.cc)
safedock_add_test(rl_docking_clearance_test docking_clearance_test.cc)
safedock_add_test(rl_docking_training_config_test docking_training_config_test.cc)
# It reads docs/learning.md and committed checkpoints from the source tree.
target_compile_definitions(rl_docking_training_config_test PRIVATE SAFEDOCK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The same tests on a forced kernel set, and a bad SAFEDOCK_SIMD refused by name.
foreach(simd generic bogus)
  add_test(NAME nn_dense_kernels_test_SAFEDOCK_SIMD_${simd}
           COMMAND nn_dense_kernels_test "ActiveDenseKernels: the most capable set, or the one SAFEDOCK_SIMD names")
  set_tests_properties(nn_dense_kernels_test_SAFEDOCK_SIMD_${simd} PROPERTIES ENVIRONMENT SAFEDOCK_SIMD=${simd})
endforeach()
foreach(test nn_mlp_test rl_ppo_loss_test rl_ppo_update_test)
  add_test(NAME ${test}_SAFEDOCK_SIMD_generic COMMAND ${test})
  set_tests_properties(${test}_SAFEDOCK_SIMD_generic PROPERTIES ENVIRONMENT SAFEDOCK_SIMD=generic)
endforeach()

# The instruction-set-specific kernel objects export nothing but their table
# function and Eigen's renamed instantiations (learning/nn/dense_kernels_isa.cc).
set(kernel_objects)
foreach(kernels IN LISTS SAFEDOCK_KERNEL_OBJECTS)
  list(APPEND kernel_objects $<TARGET_OBJECTS:${kernels}>)
endforeach()
add_test(NAME nn_kernel_symbols COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-kernel-symbols.sh ${kernel_objects})
safedock_add_test(rl_learned_policy_test learned_policy_test.cc)
