# Tests of the satellite plant (issue 3).
safedock_add_test(rotations_test rotations_test.cc)
safedock_add_test(satellite_parameters_test satellite_parameters_test.cc)
safedock_add_test(satellite_dynamics_test satellite_dynamics_test.cc)
safedock_add_test(high_gain_check_test high_gain_check_test.cc)
safedock_add_test(satellite_plant_test satellite_plant_test.cc)
