# walk_plot: line charts as PNG files, drawn and encoded by cairo (Debian libcairo2-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
file(GLOB WALK_PLOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(walk_plot STATIC ${WALK_PLOT_SOURCES})
target_include_directories(walk_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(walk_plot PRIVATE PkgConfig::CAIRO)
# Benchmarks: tests/bench/bench_plot.cpp (in walk-bench).
