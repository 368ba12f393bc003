# The flight fit is validated on tracks made in MuJoCo (throwkit_learning_mujoco).
target_link_libraries(${TEST_TARGET} PRIVATE throwkit_learning)
if(TARGET throwkit_learning_mujoco)
  target_link_libraries(${TEST_TARGET} PRIVATE throwkit_learning_mujoco)
else()
  target_compile_definitions(${TEST_TARGET} PRIVATE THROWKIT_NO_MUJOCO)
endif()
