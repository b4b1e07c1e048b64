# Tests of the generic control blocks.
safedock_add_test(trajectory_source_test trajectory_source_test.cc)
safedock_add_test(funnel_function_test funnel_function_test.cc)
safedock_add_test(funnel_violation_test funnel_violation_test.cc)
safedock_add_test(funnel_controller_test funnel_controller_test.cc)
safedock_add_test(safety_filter_test safety_filter_test.cc)
safedock_add_test(zero_policy_test zero_policy_test.cc)
safedock_add_test(uniform_random_policy_test uniform_random_policy_test.cc)
safedock_add_test(sampled_policy_test sampled_policy_test.cc)
# Counting allocations replaces malloc; AddressSanitizer does so too, so this test
# is built only without sanitizers.
if(NOT SAFEDOCK_SANITIZE)
  safedock_add_test(funnel_loop_allocation_test funnel_loop_allocation_test.cc)
endif()
safedock_add_test(dwell_time_activation_test dwell_time_activation_test.cc)
safedock_add_test(funnel_monitor_test funnel_monitor_test.cc)
safedock_add_test(tracking_error_test tracking_error_test.cc)
