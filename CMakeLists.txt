cmake_minimum_required(VERSION 3.25)
project(safedock VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------
# Options
option(SAFEDOCK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SAFEDOCK_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SAFEDOCK_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SAFEDOCK_BUILD_APPS "Build the safedock command" ON)
# The Python module `safedock` (python/, pybind11): built when Debian's python3-dev,
# pybind11-dev and python3-numpy are found; OFF skips it (docs/python.md).
option(SAFEDOCK_PYTHON "Build the Python module when pybind11 and NumPy are found" ON)
# The readers' fuzz targets as libFuzzer programs (clang only; scripts/fuzz.sh).
# Without it, tests/fuzz/ builds them with a deterministic mutation driver for ctest.
option(SAFEDOCK_FUZZ "Build the fuzz targets with libFuzzer, ASan and UBSan (clang)" OFF)
# The dense kernels of the networks are compiled for several instruction sets and
# chosen at run time (learning/nn/dense_kernels.h), so the default build is fast
# and no build flag changes the library's ABI.
if(SAFEDOCK_NATIVE_ARCH)
  message(FATAL_ERROR "SAFEDOCK_NATIVE_ARCH was removed: the network kernels choose AVX2/AVX-512 at run time, "
                      "so the default build is as fast and programs linking safedock need no flags.")
endif()
unset(SAFEDOCK_NATIVE_ARCH CACHE)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports a false -Wrestrict inside libstdc++ for `"literal" + std::string`
  # (GCC bug 105329, fixed in GCC 13).
  add_compile_options(-Wno-restrict)
endif()
if(SAFEDOCK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SAFEDOCK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SAFEDOCK_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer in every object; the fuzz targets link -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(SafedockDependencies)

# Sources include each other as "safedock/<folder>/<file>.h", exactly as an
# installed user sees them. The build tree provides that prefix with a link.
set(SAFEDOCK_BUILD_INCLUDE_DIR "${CMAKE_CURRENT_BINARY_DIR}/include")
file(MAKE_DIRECTORY "${SAFEDOCK_BUILD_INCLUDE_DIR}")
file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}" "${SAFEDOCK_BUILD_INCLUDE_DIR}/safedock" SYMBOLIC)

add_subdirectory(common)
add_subdirectory(systems)
add_subdirectory(diagrams)
add_subdirectory(learning)
# OFF only for builds that do not need planning (a developer iterating elsewhere).
option(SAFEDOCK_BUILD_PLANNING "Build planning/ (OMPL, Ipopt, FCL) into libsafedock" ON)
if(SAFEDOCK_BUILD_PLANNING)
  add_subdirectory(planning)
endif()

set(SAFEDOCK_KERNEL_OBJECT_FILES)
foreach(kernels IN LISTS SAFEDOCK_KERNEL_OBJECTS)
  list(APPEND SAFEDOCK_KERNEL_OBJECT_FILES $<TARGET_OBJECTS:${kernels}>)
endforeach()

# The public library: one shared object so that users link only Eigen besides it;
# SUNDIALS, Boost.Graph, Ipopt and OMPL stay private.
add_library(safedock SHARED
  $<TARGET_OBJECTS:safedock_common>
  $<TARGET_OBJECTS:safedock_systems>
  $<TARGET_OBJECTS:safedock_diagrams>
  $<TARGET_OBJECTS:safedock_learning>
  ${SAFEDOCK_KERNEL_OBJECT_FILES}
  $<$<BOOL:${SAFEDOCK_BUILD_PLANNING}>:$<TARGET_OBJECTS:safedock_planning>>)
add_library(safedock::safedock ALIAS safedock)
target_include_directories(safedock PUBLIC
  $<BUILD_INTERFACE:${SAFEDOCK_BUILD_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(safedock PUBLIC Eigen3::Eigen PRIVATE safedock_private_deps $<$<BOOL:${SAFEDOCK_BUILD_PLANNING}>:safedock_planning_deps>)
set_target_properties(safedock PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

# MPI, for the `safedock` command only (apps/): `mpirun -np N safedock verify|experiment`
# spreads the episodes or training runs over N processes (docs/cluster.md). The library
# never sees it. Without MPI the same command runs as one process.
option(SAFEDOCK_USE_MPI "Build the safedock command with MPI when MPI is found" ON)
if(SAFEDOCK_BUILD_APPS AND SAFEDOCK_USE_MPI)
  enable_language(C)  # FindMPI's C component needs a C compiler to test with
  find_package(MPI COMPONENTS C)
endif()
if(MPI_C_FOUND)
  message(STATUS "safedock: the safedock command is built with MPI (${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "safedock: the safedock command is built without MPI (one process)")
endif()

if(SAFEDOCK_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(SAFEDOCK_PYTHON)
  add_subdirectory(python)
endif()
if(SAFEDOCK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(examples/user_filter)
  add_subdirectory(tests)
elseif(SAFEDOCK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SAFEDOCK_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(SafedockInstall)
