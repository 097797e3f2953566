# placeholder: the actor-critic library fishrl_policy
add_library(fishrl_policy INTERFACE)
