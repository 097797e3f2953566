# fishrl-flow: flow analysis of one fish episode (docs/flow-analysis.md). The analysis pieces are a library so
# the tests can call them; the line plots are drawn by plot_flow.py (matplotlib), copied next to the binary.
add_library(fishrl_flow_analysis STATIC
  episode_pass.cpp
  analysis_window.cpp
  fish_shape.cpp
  flow_frame.cpp
  raster.cpp
  vorticity_image.cpp
  wake_profiles.cpp
  energy_per_link.cpp
  midline.cpp
  line_plots.cpp)
target_include_directories(fishrl_flow_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_flow_analysis PUBLIC fishrl_episode_source fishrl_fish)
target_compile_definitions(fishrl_flow_analysis PRIVATE FISHRL_FLOW_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_options(fishrl_flow_analysis PRIVATE ${FISHRL_WARNINGS})

add_executable(fishrl-flow main.cpp)
target_link_libraries(fishrl-flow PRIVATE fishrl_flow_analysis nlohmann_json::nlohmann_json)
target_compile_options(fishrl-flow PRIVATE ${FISHRL_WARNINGS})
# The script travels with the binary (build/bin/plot_flow.py), so a copied bin/ keeps its line plots;
# configure_file re-copies it whenever it changes.
configure_file(plot_flow.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plot_flow.py COPYONLY)
