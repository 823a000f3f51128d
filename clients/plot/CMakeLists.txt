# walk_plot: line charts as PNG files (own PNG/deflate encoder and bitmap font; no dependencies).
file(GLOB WALK_PLOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(walk_plot STATIC ${WALK_PLOT_SOURCES})
target_include_directories(walk_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Benchmarks: tests/bench/bench_plot.cpp (in walk-bench).
