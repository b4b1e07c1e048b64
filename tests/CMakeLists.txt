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

add_subdirectory(systems)
add_subdirectory(diagrams)
