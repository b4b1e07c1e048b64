# Tests of common/: one executable for all of them.
safedock_add_test(common_test
  crc32_test.cc
  atomic_file_test.cc)
# common/trajectories/: the polynomial pieces and the quintic spline.
safedock_add_test(trajectories_test
  trajectories/polynomial_piece_test.cc
  trajectories/quintic_spline_test.cc)
