# test_verifier compares the verifier with the every-sample reference (tests/reference/verifier).
target_link_libraries(${TEST_TARGET} PRIVATE throwkit_reference_verifier)
