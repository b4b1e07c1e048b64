find_package(CLI11 REQUIRED)
# JSON output of `safedock verify` (header-only; non-finite numbers become null).
find_package(nlohmann_json 3.10 REQUIRED)

# The command-line program `safedock`. Each command sets up its CLI11 subcommand in its
# own file (apps/cli.h: the registry); main.cc parses and runs the one chosen.
add_executable(safedock_cli
  main.cc
  cli.cc
  open_loop.cc
  demo_command.cc
  high_gain_command.cc
  docking_runs.cc
  episode_clearance.cc
  simulate_command.cc
  plan_command.cc
  learning_commands.cc
  experiment_command.cc
  verify_command.cc
  version.cc
  mpi_session.cc
  distributed_verification.cc
  test_failure.cc)
# Installed, the program finds libsafedock beside it in PREFIX/lib from any prefix.
set_target_properties(safedock_cli PROPERTIES OUTPUT_NAME safedock RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_compile_definitions(safedock_cli PRIVATE SAFEDOCK_VERSION="${PROJECT_VERSION}")
target_link_libraries(safedock_cli PRIVATE safedock::safedock CLI11::CLI11 nlohmann_json::nlohmann_json)
if(SAFEDOCK_BUILD_PLANNING)
  target_compile_definitions(safedock_cli PRIVATE SAFEDOCK_WITH_PLANNING)  # plan_command.cc
endif()
if(MPI_C_FOUND)
  # MPI only in apps/mpi_session.cc; every other file sees the plain MpiSession class.
  target_compile_definitions(safedock_cli PRIVATE SAFEDOCK_WITH_MPI)
  target_link_libraries(safedock_cli PRIVATE MPI::MPI_C)
endif()
install(TARGETS safedock_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
