# The matcher against its reference searches (tests/reference/matcher), over the experiment range.
target_link_libraries(${TEST_TARGET} PRIVATE throwkit_hedgehog throwkit_reference_matcher throwkit_experiments)
