add_subdirectory(common)
add_subdirectory(biped)
add_subdirectory(gait)
add_subdirectory(bundle)
