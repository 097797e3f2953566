# Flow-analysis tools (tools/episode, tools/flow; docs/flow-analysis.md). Label unit: parsing, schedules,
# period detection, body shape. Label physics: the analysis of a real 16-cells-per-length episode (mass flux
# through the wake lines, energy bookkeeping). Label integration: the tools run as a user runs them.
fishrl_test(test_flow_units SOURCES test_flow_units.cpp LIBS fishrl_flow_analysis LABEL unit)
fishrl_test(test_flow_physics SOURCES test_flow_physics.cpp LIBS fishrl_flow_analysis LABEL physics)
fishrl_test(test_flow_tools SOURCES test_flow_tools.cpp LIBS fishrl_flow_analysis fishrl_ppo LABEL integration)
