# The UNIPI pneumatic hand-tool. throwkit_pneumatic: the whole tool (parameters, launch models,
# throw logs, tool-axis IK, static-release planner) as a static library with a public
# include/throwkit_pneumatic/, for the CLI's fit-launch / make-throw-log commands, the sequence
# application and tests; the effector/pneumatic plugin module on top of it.
file(GLOB THROWKIT_PNEUMATIC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(throwkit_pneumatic STATIC ${THROWKIT_PNEUMATIC_SOURCES})
target_include_directories(throwkit_pneumatic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(throwkit_pneumatic PUBLIC throwkit_core)
target_compile_options(throwkit_pneumatic PRIVATE ${THROWKIT_WARNINGS})
set_target_properties(throwkit_pneumatic PROPERTIES POSITION_INDEPENDENT_CODE ON)

throwkit_add_plugin(throwkit_effector_pneumatic SOURCES effector_pneumatic.cpp LIBRARIES throwkit_pneumatic)
