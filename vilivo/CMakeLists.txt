add_subdirectory(core)
add_subdirectory(dataset)
add_subdirectory(frontend)
add_subdirectory(backend)
