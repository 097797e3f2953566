list(APPEND FISHRL_BENCH_LIBS fishrl_fish fishrl_env fishrl_policy)
