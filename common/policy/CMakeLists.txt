# The actor-critic (LibTorch), one definition for learner and worker: fishrl_policy.
# Headers others include without LibTorch: policy_runtime.h, weights_blob.h. actor_critic.h is for torch TUs.
add_library(fishrl_policy STATIC actor_critic.cpp policy_runtime.cpp weights_blob.cpp)
target_include_directories(fishrl_policy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fishrl_policy PUBLIC ${TORCH_LIBRARIES} fishrl_common fishrl_proto spdlog::spdlog)
target_compile_options(fishrl_policy PRIVATE ${FISHRL_WARNINGS})
