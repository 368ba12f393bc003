# test_sequence: plans with throwkit_sequence and checks collisions independently with FCL directly.
target_link_libraries(${TEST_TARGET} PRIVATE throwkit_sequence throwkit_pneumatic fcl)
