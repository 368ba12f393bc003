# The matcher against its per-query reference (tests/reference/matcher).
target_link_libraries(${TEST_TARGET} PRIVATE throwkit_hedgehog throwkit_reference_matcher throwkit_experiments)
