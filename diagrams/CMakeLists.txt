safedock_object_library(safedock_diagrams
  diagram.cc
  diagram_builder.cc
  simulator.cc
  integrators/cvode_solver.cc
  integrators/arkode_solver.cc
  integrators/rk4_solver.cc)
add_subdirectory(docking)
