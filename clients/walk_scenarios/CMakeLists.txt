# walk-scenarios: the scenario test runner over DDS (issue 6). Starts its own walk-server in
# lockstep (child process, unique robot name and domain, loopback), runs scenarios/*.yaml (or the
# named ones) through it, checks the expectations, prints a table, writes report.json and plots.
find_package(CycloneDDS REQUIRED)
add_executable(walk-scenarios main.cpp)
target_link_libraries(walk-scenarios PRIVATE walk_server walk_scenario CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(walk-scenarios walk-server)
