find_package(Catch2 2.13 REQUIRED)
include(Catch)

# safedock_add_test(<name> <sources>...): one Catch2 executable, its cases
# registered with ctest one by one.
function(safedock_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE safedock::safedock Catch2::Catch2WithMain)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  catch_discover_tests(${name} TEST_PREFIX "${name}:")
endfunction()

# Every include goes down the layers of docs/architecture.md.
add_test(NAME check_layers COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-layers.sh ${CMAKE_SOURCE_DIR})
add_test(NAME check_layers_selftest
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_layers_selftest.sh ${CMAKE_SOURCE_DIR}/scripts/check-layers.sh)
# No test name holds a ';' (ctest would split it, and the case would never run).
add_test(NAME check_test_names COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_test_names.sh ${CMAKE_CURRENT_SOURCE_DIR})
add_subdirectory(common)
add_subdirectory(systems)
add_subdirectory(diagrams)
add_subdirectory(apps)

# A user project built against `cmake --install` of this tree.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DSANITIZE=${SAFEDOCK_SANITIZE}
          "-DPYTHON=$<$<BOOL:${SAFEDOCK_PYTHON_BUILT}>:${SAFEDOCK_PYTHON_EXECUTABLE}>"
          -DWORK_DIR=${CMAKE_BINARY_DIR}/install_consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.cmake)
add_subdirectory(learning)
if(SAFEDOCK_BUILD_PLANNING)
  add_subdirectory(planning)
endif()
if(SAFEDOCK_PYTHON_BUILT AND SAFEDOCK_BUILD_APPS)
  add_subdirectory(python)
endif()
# The readers' fuzz targets (with the mutation driver unless SAFEDOCK_FUZZ).
add_subdirectory(fuzz)
