# Tests of the docking loop (issue 4).
safedock_add_test(docking_scenario_test docking_scenario_test.cc)
safedock_add_test(docking_loop_test docking_loop_test.cc)
safedock_add_test(docking_outcomes_test docking_outcomes_test.cc)
safedock_add_test(docking_verification_test docking_verification_test.cc)
