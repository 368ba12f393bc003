# test_planner verifies every plan with the every-sample reference verifier (tests/reference/verifier).
target_link_libraries(${TEST_TARGET} PRIVATE throwkit_reference_verifier)
