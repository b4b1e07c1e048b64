# Tests of the `safedock` command, run as a user runs it.
if(TARGET safedock_cli)
  safedock_add_test(open_loop_cli_test open_loop_cli_test.cc)
  target_compile_definitions(open_loop_cli_test PRIVATE SAFEDOCK_CLI="$<TARGET_FILE:safedock_cli>")
  add_dependencies(open_loop_cli_test safedock_cli)
endif()
if(TARGET safedock_cli)
  safedock_add_test(learning_cli_test learning_cli_test.cc)
  target_compile_definitions(learning_cli_test PRIVATE SAFEDOCK_CLI="$<TARGET_FILE:safedock_cli>")
  add_dependencies(learning_cli_test safedock_cli)
endif()
if(TARGET safedock_cli)
  find_package(nlohmann_json 3.10 REQUIRED)
  safedock_add_test(verify_cli_test verify_cli_test.cc)
  target_compile_definitions(verify_cli_test PRIVATE SAFEDOCK_CLI="$<TARGET_FILE:safedock_cli>")
  target_link_libraries(verify_cli_test PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(verify_cli_test safedock_cli)
endif()
if(TARGET safedock_cli)
  safedock_add_test(output_cli_test output_cli_test.cc)
  target_compile_definitions(output_cli_test PRIVATE SAFEDOCK_CLI="$<TARGET_FILE:safedock_cli>")
  add_dependencies(output_cli_test safedock_cli)
endif()
# The bytes ranks exchange, RankShare, and MpiSession's one-process fallback (the apps'
# sources compiled in, without SAFEDOCK_WITH_MPI).
safedock_add_test(episode_result_bytes_test episode_result_bytes_test.cc
  ${CMAKE_SOURCE_DIR}/apps/mpi_session.cc
  ${CMAKE_SOURCE_DIR}/apps/distributed_verification.cc ${CMAKE_SOURCE_DIR}/apps/test_failure.cc)
# `mpirun -np 2 safedock verify|experiment` against one process; registered only when
# the command is built with MPI (MPI_C_FOUND in the top-level CMakeLists.txt).
if(TARGET safedock_cli AND MPI_C_FOUND)
  set(_safedock_mpirun "${MPIEXEC_EXECUTABLE}")
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE _safedock_mpiexec_version
                  ERROR_QUIET RESULT_VARIABLE _safedock_mpiexec_result)
  if(_safedock_mpiexec_version MATCHES "Open MPI|OpenRTE")
    # CI runs as root in a container with fewer cores than ranks; containers may forbid
    # the cross-process memory copies of Open MPI's shared-memory transport.
    set(_safedock_mpirun "env OMPI_MCA_btl_vader_single_copy_mechanism=none ${_safedock_mpirun} --allow-run-as-root --oversubscribe")
  endif()
  if(SAFEDOCK_SANITIZE)
    # Open MPI 4.1 leaks at MPI_Finalize in its plugins (MCA components it has
    # dlclose'd, so LeakSanitizer cannot even name the frames to suppress them). The
    # ranks run without leak checking; each test's single-process runs of the same
    # commands keep it.
    set(_safedock_mpirun "env ASAN_OPTIONS=detect_leaks=0 ${_safedock_mpirun}")
  endif()
  safedock_add_test(mpi_cli_test mpi_cli_test.cc)
  # The launcher up to the number of ranks: "<mpiexec> [flags] -n".
  target_compile_definitions(mpi_cli_test PRIVATE SAFEDOCK_CLI="$<TARGET_FILE:safedock_cli>"
                                                  SAFEDOCK_MPIRUN="${_safedock_mpirun} ${MPIEXEC_NUMPROC_FLAG}"
                                                  $<$<BOOL:${SAFEDOCK_BUILD_PLANNING}>:SAFEDOCK_TEST_PLANNING>)
  add_dependencies(mpi_cli_test safedock_cli)
endif()
# The conventions every command follows: exit codes, --help defaults, --threads, input files, JSON.
if(TARGET safedock_cli)
  find_package(nlohmann_json 3.10 REQUIRED)
  safedock_add_test(cli_conventions_test cli_conventions_test.cc)
  target_compile_definitions(cli_conventions_test PRIVATE SAFEDOCK_CLI="$<TARGET_FILE:safedock_cli>"
                                                          $<$<BOOL:${SAFEDOCK_BUILD_PLANNING}>:SAFEDOCK_TEST_PLANNING>)
  target_link_libraries(cli_conventions_test PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(cli_conventions_test safedock_cli)
endif()
