# The Python module `safedock` (docs/python.md): a pybind11 extension
# `safedock._safedock` over libsafedock, and the pure-Python package around it
# (python/safedock/). Optional: built when Debian's python3-dev, pybind11-dev and
# python3-numpy are found. Nothing of the library depends on this folder.
#
# Build tree: build/python/safedock/ is an importable package (PYTHONPATH=build/python).
# Install: PREFIX/lib/python3/dist-packages/safedock (PYTHONPATH=PREFIX/lib/python3/dist-packages).
if(SAFEDOCK_SANITIZE OR SAFEDOCK_FUZZ)
  message(STATUS "safedock: the Python module is not built with sanitizers (python3 would need the ASan runtime preloaded)")
  return()
endif()

# Debian's interpreter, not one first on PATH (pyenv shims etc.): its numpy, torch and
# dist-packages are the ones the module is for.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the safedock module is built for")
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "safedock: the Python module is not built (needs python3-dev, pybind11-dev and python3-numpy: "
                 "scripts/install-deps.sh)")
  return()
endif()
message(STATUS "safedock: the Python module is built for ${Python3_EXECUTABLE} (${Python3_VERSION}, pybind11 ${pybind11_VERSION})")
set(SAFEDOCK_PYTHON_BUILT ON PARENT_SCOPE)
set(SAFEDOCK_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" PARENT_SCOPE)

set(package_dir "${CMAKE_CURRENT_BINARY_DIR}/safedock")
set(SAFEDOCK_PYTHON_PATH "${CMAKE_CURRENT_BINARY_DIR}" PARENT_SCOPE)

# One translation unit per topic, so that none is huge and -j2 builds them side by side.
pybind11_add_module(safedock_python MODULE NO_EXTRAS  # no LTO: it doubles the link time for nothing measurable
  src/module.cc
  src/numpy_conversions.cc
  src/bind_scenario.cc
  src/bind_environments.cc
  src/bind_episodes.cc
  src/bind_policies.cc
  src/bind_diagrams.cc
  src/bind_blocks.cc
  src/config_fields.cc
  $<$<BOOL:${SAFEDOCK_BUILD_PLANNING}>:src/bind_planning.cc>)
target_link_libraries(safedock_python PRIVATE safedock::safedock)
target_include_directories(safedock_python PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_compile_definitions(safedock_python PRIVATE
  SAFEDOCK_VERSION_STRING="${PROJECT_VERSION}"
  $<$<BOOL:${SAFEDOCK_BUILD_PLANNING}>:SAFEDOCK_PYTHON_PLANNING>)
set_target_properties(safedock_python PROPERTIES
  OUTPUT_NAME _safedock
  LIBRARY_OUTPUT_DIRECTORY "${package_dir}"
  # The installed module finds libsafedock from PREFIX/lib/python3/dist-packages/safedock.
  INSTALL_RPATH "$ORIGIN/../../../../${CMAKE_INSTALL_LIBDIR}")

# The pure-Python part is copied next to the extension, so the build tree imports as installed.
set(python_sources __init__.py environments.py spaces.py)
foreach(source IN LISTS python_sources)
  configure_file("${CMAKE_CURRENT_SOURCE_DIR}/safedock/${source}" "${package_dir}/${source}" COPYONLY)
endforeach()

set(SAFEDOCK_PYTHON_INSTALL_DIR "lib/python3/dist-packages/safedock")
install(TARGETS safedock_python LIBRARY DESTINATION "${SAFEDOCK_PYTHON_INSTALL_DIR}")
list(TRANSFORM python_sources PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/safedock/")
install(FILES ${python_sources} DESTINATION "${SAFEDOCK_PYTHON_INSTALL_DIR}")
