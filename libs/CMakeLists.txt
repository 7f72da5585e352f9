# Layered, never including upward: common -> biped -> (gait -> stumble -> reach -> ...).
add_subdirectory(common)
add_subdirectory(biped)
add_subdirectory(gait)
add_subdirectory(stumble)
add_subdirectory(tracking)
add_subdirectory(reach)
add_subdirectory(targetset)
add_subdirectory(planner)
add_subdirectory(online)
add_subdirectory(experiment)
add_subdirectory(bundle)
# Beside the layers, used only by services and tools: DDS (idl/ types, XML profiles).
add_subdirectory(transport)
