# test_fcl links the FCL checker library directly (and loads the plugin through the registry),
# its reference fcl_check::v1 (tests/reference/fcl_v1) and the experiment range.
target_link_libraries(${TEST_TARGET} PRIVATE throwkit_fcl throwkit_reference_fcl_v1 throwkit_experiments)
