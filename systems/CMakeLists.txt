safedock_object_library(safedock_systems
  framework/abstract_value.cc
  framework/context.cc
  framework/system.cc
  framework/leaf_system.cc
  primitives/constant_vector_source.cc
  primitives/gain.cc
  primitives/adder.cc
  primitives/multiplier.cc
  primitives/saturation.cc
  primitives/multiplexer.cc
  primitives/demultiplexer.cc
  primitives/integrator.cc
  primitives/zero_order_hold.cc
  primitives/vector_log_sink.cc)
# Each domain folder adds its own sources.
add_subdirectory(satellite)
add_subdirectory(control)
