# A throwkit flight plugin built outside the throwkit source tree, and a config that uses it.
# On its own:
#   cmake -S examples/flight_plugin -B build -DCMAKE_PREFIX_PATH=<throwkit prefix>
#   cmake --build build
#   throwkit-conformance build/libexample_linear_drag.so          # the interface checks
#   throwkit plan --config build/panda_ball_linear_drag.yaml       # plans with it
cmake_minimum_required(VERSION 3.25)
project(throwkit_example_flight_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
if(NOT throwkit_FOUND)
  find_package(throwkit 0.1 REQUIRED)
endif()

# A MODULE library named libexample_linear_drag.so, in this folder's build directory.
throwkit_add_plugin(example_linear_drag SOURCES linear_drag.cpp)

# The config: the shipped Panda and ball (THROWKIT_DATA_DIR, from find_package(throwkit)) with
# the new flight model; `plugin_paths: [.]` makes throwkit load the plugin from the folder the
# config is in, which is where the plugin is built.
configure_file(panda_ball_linear_drag.yaml.in ${CMAKE_CURRENT_BINARY_DIR}/panda_ball_linear_drag.yaml @ONLY)
