# Tests of the `safedock` command, run as a user runs it.
if(TARGET safedock_cli)
  safedock_add_test(open_loop_cli_test open_loop_cli_test.cc)
  target_compile_definitions(open_loop_cli_test PRIVATE SAFEDOCK_CLI="$<TARGET_FILE:safedock_cli>")
  add_dependencies(open_loop_cli_test safedock_cli)
endif()
