# The torque check recomputes planned torques with MuJoCo's mj_inverse (Debian libmujoco-dev).
if(THROWKIT_WITH_MUJOCO)
  find_package(mujoco QUIET)
endif()
if(mujoco_FOUND)
  target_link_libraries(${TEST_TARGET} PRIVATE mujoco::mujoco)
  target_compile_definitions(${TEST_TARGET} PRIVATE THROWKIT_HAVE_MUJOCO=1)
endif()
set(TEST_LABELS mujoco)
