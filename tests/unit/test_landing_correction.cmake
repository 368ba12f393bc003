# The flight fit is validated on tracks made in MuJoCo (throwkit_learning_mujoco).
target_link_libraries(${TEST_TARGET} PRIVATE throwkit_learning)
if(TARGET throwkit_learning_mujoco)
  target_link_libraries(${TEST_TARGET} PRIVATE throwkit_learning_mujoco)
else()
  target_compile_definitions(${TEST_TARGET} PRIVATE THROWKIT_NO_MUJOCO)
endif()
# bench/results/learning-2026-12-22/online_correction.csv is what its README's command makes.
if(TARGET throwkit-online-correction)
  add_dependencies(${TEST_TARGET} throwkit-online-correction)
  add_test(NAME online_correction_result_reproduces
    COMMAND sh -c "\"$<TARGET_FILE:throwkit-online-correction>\" --out \"${CMAKE_BINARY_DIR}/online_correction_check.csv\" --seed 1 >/dev/null && \"${CMAKE_COMMAND}\" -E compare_files \"${CMAKE_BINARY_DIR}/online_correction_check.csv\" \"${PROJECT_SOURCE_DIR}/bench/results/learning-2026-12-22/online_correction.csv\" && \"${CMAKE_COMMAND}\" -E compare_files \"${CMAKE_BINARY_DIR}/online_correction_check.csv\" \"${PROJECT_SOURCE_DIR}/data/learning/online_correction_synthetic.csv\"")
endif()
