# Planning (issue 6): OMPL paths, Ipopt splines, FCL clearance. The three libraries
# are used only by this folder's .cc files and linked privately into libsafedock.
find_package(ompl REQUIRED)            # Debian's libompl-dev ships omplConfig.cmake
find_package(fcl 0.7 REQUIRED)         # target fcl (with libccd)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED ipopt)  # coinor-libipopt-dev 3.11

# Only include folders, libraries and HAVE_CSTDDEF from ipopt.pc: its cflags also say
# -std=c++11, which must not override the project's C++20.
add_library(safedock_planning_deps INTERFACE)
target_include_directories(safedock_planning_deps SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS} ${IPOPT_INCLUDE_DIRS})
target_compile_definitions(safedock_planning_deps INTERFACE HAVE_CSTDDEF)
target_link_libraries(safedock_planning_deps INTERFACE ${OMPL_LIBRARIES} fcl ${IPOPT_LINK_LIBRARIES})

safedock_object_library(safedock_planning
  scene.cc
  collision_world.cc
  arm_inverse_kinematics.cc
  arm_path_planner.cc
  spline_smoother.cc
  tube_certificate.cc
  funnel_shaping.cc
  scene_clearance.cc
  reference_planner.cc
  reference_figures.cc
  docking/docking_planning.cc)  # planning joined to the docking application
target_link_libraries(safedock_planning PRIVATE safedock_planning_deps)
