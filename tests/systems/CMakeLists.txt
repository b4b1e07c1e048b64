add_subdirectory(framework)
add_subdirectory(primitives)
add_subdirectory(satellite)
