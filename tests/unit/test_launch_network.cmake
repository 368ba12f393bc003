target_link_libraries(${TEST_TARGET} PRIVATE throwkit_learning throwkit_pneumatic ${THROWKIT_OPENCV_ML} ${THROWKIT_OPENCV_CORE})
target_include_directories(${TEST_TARGET} SYSTEM PRIVATE ${THROWKIT_OPENCV_INCLUDE})
