# test_pneumatic_sim links the pneumatic tool's library (plugins/effector_pneumatic) directly.
target_link_libraries(${TEST_TARGET} PRIVATE throwkit_pneumatic)
