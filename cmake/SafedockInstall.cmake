# Installs the library, its headers under include/safedock/ and a CMake package
# so that a user project can `find_package(safedock)` and link `safedock::safedock`.
include(CMakePackageConfigHelpers)

install(TARGETS safedock EXPORT safedockTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Public headers keep their folder layout below include/safedock/. Headers in an
# `internal/` folder are private (their interface uses yaml-cpp etc.): not installed.
foreach(dir common systems diagrams planning learning)
  if(EXISTS "${PROJECT_SOURCE_DIR}/${dir}")
    install(DIRECTORY "${PROJECT_SOURCE_DIR}/${dir}/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/safedock/${dir}"
      FILES_MATCHING PATTERN "*.h" PATTERN "sundials_support.h" EXCLUDE PATTERN "internal" EXCLUDE)
  endif()
endforeach()
install(FILES "${PROJECT_SOURCE_DIR}/safedock.h" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/safedock")

install(EXPORT safedockTargets NAMESPACE safedock:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/safedock)
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/safedockConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/safedockConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/safedock)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/safedockConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/safedockConfig.cmake" "${PROJECT_BINARY_DIR}/safedockConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/safedock)
