# The targets over the experiment range (core/apps/experiments).
target_link_libraries(${BENCH_TARGET} PRIVATE throwkit_experiments)
