# Examples of the throwkit C++ API, built against an installed throwkit:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<throwkit prefix, e.g. /usr>
#   cmake --build build-examples
#   build-examples/plan_one_throw                 # the shipped configs/panda_ball.yaml
#   build-examples/replan_moving_box
#   build-examples/plan_one_throw build-examples/flight_plugin/panda_ball_linear_drag.yaml
cmake_minimum_required(VERSION 3.25)
project(throwkit_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# throwkit::core (the library), throwkit::experiments and throwkit::sequence (applications),
# throwkit_add_plugin() and THROWKIT_DATA_DIR (the shipped configs, robots, objects).
find_package(throwkit 0.1 REQUIRED)

add_executable(plan_one_throw plan_one_throw.cpp)
target_link_libraries(plan_one_throw PRIVATE throwkit::core throwkit::experiments)

add_executable(replan_moving_box replan_moving_box.cpp)
target_link_libraries(replan_moving_box PRIVATE throwkit::core)

add_subdirectory(flight_plugin)
