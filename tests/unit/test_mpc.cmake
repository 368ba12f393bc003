# test_mpc links the MPC solver (and through it the OTG) directly; throwkit_mpc/throw_state_sampler.hpp
# gives the seeded requests.
target_link_libraries(${TEST_TARGET} PRIVATE throwkit_mpc)
