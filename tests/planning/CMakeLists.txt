# Planning (issue 6): scene, FCL distances, OMPL planner, Ipopt smoother, tube
# certificate, reference files and the closed loop with a planned reference.
safedock_add_test(planning_reference_file_test reference_file_test.cc)
safedock_add_test(planning_scene_test scene_test.cc)
safedock_add_test(planning_collision_test collision_world_test.cc)
safedock_add_test(planning_planner_test arm_path_planner_test.cc)
# It reads OMPL's log level and seed itself: the planner must leave both alone.
find_package(Threads REQUIRED)
target_link_libraries(planning_planner_test PRIVATE safedock_planning_deps Threads::Threads)
safedock_add_test(planning_smoother_test spline_smoother_test.cc)
safedock_add_test(planning_certificate_test tube_certificate_test.cc)
safedock_add_test(planning_closed_loop_test closed_loop_test.cc)
safedock_add_test(planning_shaped_tube_test shaped_tube_test.cc)
safedock_add_test(planning_docking_test docking_planning_test.cc)
# `safedock plan`, run as a user runs it.
if(TARGET safedock_cli)
  safedock_add_test(planning_cli_test plan_cli_test.cc)
  target_compile_definitions(planning_cli_test PRIVATE SAFEDOCK_CLI="$<TARGET_FILE:safedock_cli>")
  add_dependencies(planning_cli_test safedock_cli)
endif()
