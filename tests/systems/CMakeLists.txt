add_subdirectory(framework)
add_subdirectory(primitives)
add_subdirectory(satellite)
add_subdirectory(control)
