# placeholder: fishrl_ppo
add_library(fishrl_ppo INTERFACE)
