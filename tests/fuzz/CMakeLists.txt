# Fuzz targets of the file readers (docs/testing.md#fuzzing): one <reader>_fuzz.cc
# each, defining LLVMFuzzerTestOneInput, and a seed corpus in corpus/<reader>/.
# With SAFEDOCK_FUZZ (clang) each is a libFuzzer program (scripts/fuzz.sh runs them);
# otherwise each links the deterministic mutation driver and ctest runs it as the
# test fuzz_<reader>: the corpus and a fixed-seed set of mutations.
set(SAFEDOCK_FUZZ_READERS scenario training_config reference_file csv checkpoint checkpoint_contents)
if(SAFEDOCK_BUILD_PLANNING)
  list(APPEND SAFEDOCK_FUZZ_READERS scene)
endif()
# Inputs per driver run besides the corpus (a few seconds each in a Release build).
set(SAFEDOCK_FUZZ_DRIVER_MUTATIONS 3000 CACHE STRING "mutations the deterministic fuzz driver runs per target")

if(NOT SAFEDOCK_FUZZ)
  add_library(safedock_fuzz_driver OBJECT mutation_driver.cc)
  target_include_directories(safedock_fuzz_driver PRIVATE ${CMAKE_SOURCE_DIR})
endif()

foreach(reader IN LISTS SAFEDOCK_FUZZ_READERS)
  set(target ${reader}_fuzz)
  add_executable(${target} ${reader}_fuzz.cc)
  target_link_libraries(${target} PRIVATE safedock::safedock)
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR})
  if(SAFEDOCK_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:safedock_fuzz_driver>)
    add_test(NAME fuzz_${reader}
             COMMAND ${target} --mutations ${SAFEDOCK_FUZZ_DRIVER_MUTATIONS} --seed 1 --timeout 20
                     ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${reader})
    set_tests_properties(fuzz_${reader} PROPERTIES TIMEOUT 600)
  endif()
endforeach()
if(SAFEDOCK_FUZZ)
  list(TRANSFORM SAFEDOCK_FUZZ_READERS APPEND _fuzz OUTPUT_VARIABLE fuzz_targets)
  add_custom_target(fuzz_targets DEPENDS ${fuzz_targets})
endif()
