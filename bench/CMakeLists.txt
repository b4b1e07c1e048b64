find_package(benchmark REQUIRED)

# safedock_add_benchmark(<name> <sources>...): a Google Benchmark program.
function(safedock_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE safedock::safedock benchmark::benchmark_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
endfunction()

safedock_add_benchmark(simulator_bench simulator_bench.cc)
safedock_add_benchmark(satellite_dynamics_bench satellite_dynamics_bench.cc)
safedock_add_benchmark(docking_episode_bench docking_episode_bench.cc)
safedock_add_benchmark(learning_bench learning_bench.cc)
if(SAFEDOCK_BUILD_PLANNING)
  safedock_add_benchmark(planning_bench planning_bench.cc)
endif()
