# Finds safedock's dependencies (all from Debian 12 packages; see scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)   # Boost.Graph is header-only
find_package(yaml-cpp REQUIRED)     # scenario files
find_package(Threads REQUIRED)      # the vectorised environment runner
find_package(nlohmann_json 3.10 REQUIRED)  # summary.json of a verification (header-only, in .cc files)

# SUNDIALS 6.4: Debian's CMake config drags in MPI/PETSc/hypre targets, so the
# few libraries we use are found by name.
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
set(_safedock_sundials_libs)
foreach(lib cvode arkode nvecserial sunmatrixdense sunlinsoldense sunnonlinsolfixedpoint sunnonlinsolnewton generic)
  find_library(SUNDIALS_${lib}_LIBRARY sundials_${lib} REQUIRED)
  list(APPEND _safedock_sundials_libs ${SUNDIALS_${lib}_LIBRARY})
endforeach()

# Everything the library uses privately; never part of the installed interface.
add_library(safedock_private_deps INTERFACE)
target_include_directories(safedock_private_deps SYSTEM INTERFACE ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(safedock_private_deps INTERFACE ${_safedock_sundials_libs} Boost::headers yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)

# Object libraries compile with the library's include layout.
function(safedock_object_library name)
  add_library(${name} OBJECT ${ARGN})
  target_include_directories(${name} PUBLIC ${SAFEDOCK_BUILD_INCLUDE_DIR})
  target_link_libraries(${name} PUBLIC Eigen3::Eigen PRIVATE safedock_private_deps)
endfunction()
