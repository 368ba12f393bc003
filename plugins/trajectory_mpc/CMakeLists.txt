# throwkit_mpc: the MPC solver as a small static library with a public include/
# (throwkit_mpc/mpc.hpp; throwkit_mpc/throw_state_sampler.hpp, the seeded throw requests of its
# tests and bench), and the trajectory/mpc plugin on top of it. NLopt (SLSQP) through its C API;
# the jerk-limited OTG gives the warm start and the braking profiles, reached only through the
# throwkit_otg library and its public headers.
add_library(throwkit_mpc STATIC src/mpc.cpp)
target_include_directories(throwkit_mpc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(throwkit_mpc PUBLIC throwkit_core throwkit_otg PRIVATE NLopt::nlopt)
target_compile_options(throwkit_mpc PRIVATE ${THROWKIT_WARNINGS})
set_target_properties(throwkit_mpc PROPERTIES POSITION_INDEPENDENT_CODE ON)

throwkit_add_plugin(throwkit_trajectory_mpc SOURCES src/trajectory_mpc.cpp LIBRARIES throwkit_mpc)
