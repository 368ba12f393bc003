# bench_serve draws its targets with experiments::TargetStream and spawns the throwkit program.
target_link_libraries(${BENCH_TARGET} PRIVATE throwkit_experiments)
add_dependencies(${BENCH_TARGET} throwkit)
