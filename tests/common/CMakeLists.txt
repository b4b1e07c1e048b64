# Tests of common/: one executable for all of them.
safedock_add_test(common_test
  crc32_test.cc
  atomic_file_test.cc
  output_lock_test.cc
  output_folder_test.cc
  format_test.cc
  cross_entropy_search_test.cc
  gnuplot_figure_test.cc
  input_checks_test.cc)
# common/trajectories/: the polynomial pieces and the quintic spline.
safedock_add_test(trajectories_test
  trajectories/polynomial_piece_test.cc
  trajectories/quintic_spline_test.cc)
# common/internal/: the YAML reading helper (its header uses yaml-cpp, so its test
# links yaml-cpp itself; the header is private and not installed).
safedock_add_test(yaml_reader_test yaml_reader_test.cc)
target_link_libraries(yaml_reader_test PRIVATE yaml-cpp)
# common/config_schema.h with its private YAML reader (yaml-cpp, as above).
safedock_add_test(config_schema_test config_schema_test.cc)
target_link_libraries(config_schema_test PRIVATE yaml-cpp)
