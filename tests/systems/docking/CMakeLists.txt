# Tests of the docking application's blocks and reference.
safedock_add_test(paper_reference_test paper_reference_test.cc)
safedock_add_test(docking_reward_signals_test docking_reward_signals_test.cc)
