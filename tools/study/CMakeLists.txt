# fishrl-study-stats: a study's margins over seeds (intervals, verdicts, domination counts, paired differences)
# as markdown; deploy/study-summary.sh appends it to OUT/summary.md. The arithmetic is a library so the tests can
# call it (tests/unit/test_study_stats.cpp). CLI11 is header-only (libcli11-dev), like the other tools' mains.
add_library(fishrl_study_stats STATIC study_stats.cpp)
target_include_directories(fishrl_study_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(fishrl_study_stats PRIVATE ${FISHRL_WARNINGS})

add_executable(fishrl-study-stats study_stats_main.cpp)
target_link_libraries(fishrl-study-stats PRIVATE fishrl_study_stats)
target_compile_options(fishrl-study-stats PRIVATE ${FISHRL_WARNINGS})
