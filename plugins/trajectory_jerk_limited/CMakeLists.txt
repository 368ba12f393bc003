# throwkit_otg: the OTG core and its bridge to throwkit::Trajectory as a small static library with
# a public include/ (throwkit_otg/otg.hpp, throwkit_otg/otg_trajectory.hpp), usable without the
# plugin machinery: the MPC plugin's warm start, tests and the bench link it. The
# trajectory/jerk_limited plugin sits on top of it.
add_library(throwkit_otg STATIC src/otg.cpp src/otg_trajectory.cpp)
target_include_directories(throwkit_otg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(throwkit_otg PUBLIC throwkit_core)
target_compile_options(throwkit_otg PRIVATE ${THROWKIT_WARNINGS})
set_target_properties(throwkit_otg PROPERTIES POSITION_INDEPENDENT_CODE ON)

throwkit_add_plugin(throwkit_trajectory_jerk_limited SOURCES src/trajectory_jerk_limited.cpp
  LIBRARIES throwkit_otg)
