target_link_libraries(${TEST_TARGET} PRIVATE throwkit_pneumatic)
