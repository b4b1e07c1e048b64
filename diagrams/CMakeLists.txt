safedock_object_library(safedock_diagrams
  diagram.cc
  open_loop.cc
  diagram_builder.cc
  simulator.cc
  simulator_status.cc
  integrators/cvode_solver.cc
  integrators/arkode_solver.cc
  integrators/rk4_solver.cc
  integrators/dopri5_solver.cc)
add_subdirectory(docking)
# New files of the docking application (diagrams/docking/CMakeLists.txt lists the others).
target_sources(safedock_diagrams PRIVATE docking/episode_result_bytes.cc)
