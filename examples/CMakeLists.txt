# Example programs of the client library (docs/CLIENT.md). They use the same target names as a
# project built against the installed package (find_package(humanoid_walk)).
add_executable(walk-route-example walk_route.cpp)
target_link_libraries(walk-route-example PRIVATE humanoid_walk::client)

if(WALK_BUILD_TESTS)
  enable_testing()
  # The example walks its default route on a lockstep walk-server of the small robot.
  add_test(NAME example_walk_route
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/with_server.sh $<TARGET_FILE:walk-server> --
            $<TARGET_FILE:walk-route-example>)
  set_tests_properties(example_walk_route PROPERTIES LABELS examples TIMEOUT 300
    ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/server/config/cyclonedds-loopback.xml")
endif()
