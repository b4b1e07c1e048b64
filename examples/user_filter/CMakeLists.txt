# The worked user filter of docs/control.md: a program that registers it and runs a
# scenario naming it, and the same filter as a library that Python loads.
add_executable(run_user_filter run_user_filter.cc joint_pd_filter.cc)
target_link_libraries(run_user_filter PRIVATE safedock::safedock)
add_library(safedock_joint_pd_filter MODULE joint_pd_plugin.cc joint_pd_filter.cc)
target_link_libraries(safedock_joint_pd_filter PRIVATE safedock::safedock)

if(SAFEDOCK_BUILD_TESTS)
  # The program chooses its own filter by name from a scenario file; a bad setting of
  # it is refused with the key, the line and the range.
  add_test(NAME example_user_filter_runs
           COMMAND run_user_filter ${CMAKE_CURRENT_SOURCE_DIR}/joint_pd.scenario.yaml 2)
  set_tests_properties(example_user_filter_runs PROPERTIES
                       PASS_REGULAR_EXPRESSION "episode 1: filter joint_pd, [1-9][0-9]* interventions")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_gain.scenario.yaml "safety_filter:\n  kind: joint_pd\n  kp: -1\n")
  add_test(NAME example_user_filter_refuses_bad_gain
           COMMAND run_user_filter ${CMAKE_CURRENT_BINARY_DIR}/bad_gain.scenario.yaml)
  set_tests_properties(example_user_filter_refuses_bad_gain PROPERTIES
                       PASS_REGULAR_EXPRESSION "bad_gain.scenario.yaml:3: safety_filter.kp = -1 is out of range, expected 0 < kp < inf"
                       WILL_FAIL FALSE)
endif()
