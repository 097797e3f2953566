list(APPEND FISHRL_BENCH_LIBS fishrl_cfd)
