# placeholder: fishrl_cfd
add_library(fishrl_cfd INTERFACE)
