# Installs the built tree into a fresh prefix, then configures, builds and runs the
# consumer project against it, as a user would. Called by ctest with
# -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... [-DSANITIZE=ON] [-DPYTHON=/usr/bin/python3]
# With PYTHON (the module was built), the installed Python package is imported from the
# prefix and steps an environment.
# A sanitized library needs a sanitized executable (the runtime must load first).
file(REMOVE_RECURSE "${WORK_DIR}")
set(consumer_flags "")
if(SANITIZE)
  set(consumer_flags "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined")
endif()
foreach(step
    "${CMAKE_COMMAND};--install;${BUILD_DIR};--prefix;${WORK_DIR}/prefix"
    "${CMAKE_COMMAND};-S;${SOURCE_DIR}/tests/install/consumer;-B;${WORK_DIR}/build;-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix;-DCMAKE_BUILD_TYPE=Release;${consumer_flags}"
    "${CMAKE_COMMAND};--build;${WORK_DIR}/build"
    "${WORK_DIR}/build/consumer")
  execute_process(COMMAND ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step '${step}' failed (${rc}):\n${out}\n${err}")
  endif()
endforeach()
# Private headers (internal/ folders: their interfaces use yaml-cpp etc.) are not
# installed, and no installed header includes a library the user does not link.
file(GLOB_RECURSE installed_internal "${WORK_DIR}/prefix/include/safedock/*/internal/*")
if(installed_internal)
  message(FATAL_ERROR "private headers were installed: ${installed_internal}")
endif()
file(GLOB_RECURSE installed_headers "${WORK_DIR}/prefix/include/safedock/*.h")
foreach(header IN LISTS installed_headers)
  file(STRINGS "${header}" heavy REGEX "^#include <(yaml-cpp|boost|ompl|fcl|coin|CLI|sundials|cvode|arkode)/")
  if(heavy)
    message(FATAL_ERROR "installed header ${header} includes a private dependency: ${heavy}")
  endif()
endforeach()
# The installed program runs from its prefix with no environment variables (its
# RUNPATH is $ORIGIN/../lib): --version, config and a one-episode simulate.
set(installed "${WORK_DIR}/prefix/bin/safedock")
foreach(args "--version" "config" "simulate;--episodes;1;--out;${WORK_DIR}/simulate")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH "${installed}" ${args}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE run_out ERROR_VARIABLE run_err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the installed '${installed} ${args}' failed (${rc}):\n${run_out}\n${run_err}")
  endif()
endforeach()
if(NOT EXISTS "${WORK_DIR}/simulate/summary.json")
  message(FATAL_ERROR "the installed safedock simulate wrote no summary.json")
endif()
if(PYTHON)
  set(site "${WORK_DIR}/prefix/lib/python3/dist-packages")
  string(CONCAT script "import safedock, numpy as np\n"
                       "assert safedock.__file__.startswith('${site}/'), safedock.__file__\n"
                       "env = safedock.DockingEnv()\n"
                       "obs, info = env.reset(seed=0)\n"
                       "obs, reward, terminated, truncated, info = env.step(np.zeros(9))\n"
                       "assert obs.shape == (37,) and np.isfinite(reward) and not terminated\n"
                       "print('installed safedock', safedock.__version__, 'stepped: reward', reward)\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH "PYTHONPATH=${site}" PYTHONDONTWRITEBYTECODE=1
                          "${PYTHON}" -c "${script}"
                  WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE py_out ERROR_VARIABLE py_err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the installed Python module failed (${rc}):\n${py_out}\n${py_err}")
  endif()
  message(STATUS "${py_out}")
endif()
message(STATUS "consumer built and ran against the install tree: ${out}")
