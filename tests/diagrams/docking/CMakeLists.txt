# Tests of the docking loop (issue 4).
safedock_add_test(docking_scenario_test docking_scenario_test.cc)
# It reads docs/control.md from the source tree.
target_compile_definitions(docking_scenario_test PRIVATE SAFEDOCK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
safedock_add_test(docking_loop_test docking_loop_test.cc)
safedock_add_test(docking_outcomes_test docking_outcomes_test.cc)
safedock_add_test(docking_verification_test docking_verification_test.cc)
safedock_add_test(safety_layer_registry_test safety_layer_registry_test.cc
                  ${CMAKE_SOURCE_DIR}/examples/user_filter/joint_pd_filter.cc)
