
add_subdirectory(runner)
