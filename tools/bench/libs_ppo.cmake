list(APPEND FISHRL_BENCH_LIBS fishrl_ppo fishrl_policy fishrl_env)
