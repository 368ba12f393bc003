# feasibility/hedgehog: the Velocity Hedgehog (exact zonotope speeds) and the BRT matcher.
# The reusable maths, the VH builder and the matcher live in a static library with a public
# include/ (throwkit_hedgehog/) that the plugin, the CLI, the tests and the bench link.
add_library(throwkit_hedgehog STATIC src/zonotope.cpp src/hedgehog.cpp src/matcher.cpp)
target_include_directories(throwkit_hedgehog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(throwkit_hedgehog PUBLIC throwkit_core PRIVATE Threads::Threads)
target_compile_options(throwkit_hedgehog PRIVATE ${THROWKIT_WARNINGS})

throwkit_add_plugin(throwkit_feasibility_hedgehog SOURCES src/plugin.cpp LIBRARIES throwkit_hedgehog)
