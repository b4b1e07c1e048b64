# The Python module's tests (unittest, Debian's python3): one ctest per file, run
# against the build tree's package (PYTHONPATH=build/python). docking_env_reference is
# the C++ truth the environment tests compare with bit for bit.
add_executable(docking_env_reference docking_env_reference.cc)
target_link_libraries(docking_env_reference PRIVATE safedock::safedock)

set(python_test_environment
  "PYTHONPATH=${SAFEDOCK_PYTHON_PATH}"
  "SAFEDOCK_ENV_REFERENCE=$<TARGET_FILE:docking_env_reference>"
  "SAFEDOCK_CLI=$<TARGET_FILE:safedock_cli>"
  "SAFEDOCK_JOINT_PD_FILTER=$<TARGET_FILE:safedock_joint_pd_filter>"
  "SAFEDOCK_RUN_USER_FILTER=$<TARGET_FILE:run_user_filter>"
  "SAFEDOCK_EXAMPLES=${CMAKE_SOURCE_DIR}/examples"
  "PYTHONDONTWRITEBYTECODE=1")
foreach(name scenario environments gil episodes policies diagrams planning user_filter)
  if(name STREQUAL "planning" AND NOT SAFEDOCK_BUILD_PLANNING)
    continue()
  endif()
  add_test(NAME python_${name} COMMAND ${SAFEDOCK_PYTHON_EXECUTABLE} -m unittest -v test_${name}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${python_test_environment}")
endforeach()

# The examples with short settings (examples/python/); the PyTorch one only if torch imports.
add_test(NAME python_example_random_rollout
         COMMAND ${SAFEDOCK_PYTHON_EXECUTABLE} ${CMAKE_SOURCE_DIR}/examples/python/random_rollout.py --envs 2 --steps 30)
add_test(NAME python_example_wiring_a_diagram
         COMMAND ${SAFEDOCK_PYTHON_EXECUTABLE} ${CMAKE_SOURCE_DIR}/examples/python/wiring_a_diagram.py)
add_test(NAME python_example_reinforce_torch
         COMMAND ${SAFEDOCK_PYTHON_EXECUTABLE} ${CMAKE_SOURCE_DIR}/examples/python/reinforce_torch.py --iterations 2 --envs 4)
set_tests_properties(python_example_random_rollout python_example_wiring_a_diagram python_example_reinforce_torch
                     PROPERTIES ENVIRONMENT "${python_test_environment}")
# Exit code 77 (torch missing) skips rather than fails.
set_tests_properties(python_example_reinforce_torch PROPERTIES SKIP_RETURN_CODE 77)
