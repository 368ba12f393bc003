# test_pneumatic links the pneumatic tool's library (plugins/effector_pneumatic) directly and loads
# the plugin through the registry.
target_link_libraries(${TEST_TARGET} PRIVATE throwkit_pneumatic)
