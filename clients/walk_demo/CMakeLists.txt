# walk-demo: starts a walk-server, walks the small robot along a route, puts a block on its path
# mid-walk and walks around it (issue 6's main command).
find_package(CycloneDDS REQUIRED)
add_executable(walk-demo main.cpp)
target_link_libraries(walk-demo PRIVATE walk_server CLI11::CLI11)
add_dependencies(walk-demo walk-server)
