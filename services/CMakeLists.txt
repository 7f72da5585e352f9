add_subdirectory(common)
add_subdirectory(knee_tracker)
add_subdirectory(simulator)
