# Command-line tools; never linked into libs/.
add_subdirectory(simulate)
add_subdirectory(offline)
add_subdirectory(experiment)
add_subdirectory(launch)
add_subdirectory(replay)
add_subdirectory(bench)
add_subdirectory(config)
