# One test file per primitive, one executable for all of them.
safedock_add_test(primitives_test
  constant_vector_source_test.cc
  clock_test.cc
  gain_test.cc
  adder_test.cc
  multiplier_test.cc
  saturation_test.cc
  sampled_gaussian_noise_test.cc
  multiplexer_test.cc
  demultiplexer_test.cc
  integrator_test.cc
  zero_order_hold_test.cc
  vector_log_sink_test.cc
  running_maximum_sink_test.cc)
