safedock_add_test(diagram_builder_test diagram_builder_test.cc)
safedock_add_test(diagram_test diagram_test.cc)
safedock_add_test(simulator_test simulator_test.cc)
safedock_add_test(simulator_events_test simulator_events_test.cc)
safedock_add_test(simulator_termination_test simulator_termination_test.cc)
safedock_add_test(simulator_threads_test simulator_threads_test.cc)
find_package(Threads REQUIRED)
target_link_libraries(simulator_threads_test PRIVATE Threads::Threads)
# Counting allocations replaces malloc; AddressSanitizer does so too, so this test
# is built only without sanitizers.
if(NOT SAFEDOCK_SANITIZE)
  safedock_add_test(simulator_allocation_test simulator_allocation_test.cc)
endif()
add_subdirectory(docking)
