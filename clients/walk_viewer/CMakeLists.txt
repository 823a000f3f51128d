# walk-viewer (docs/VIEWER.md): the browser view of walk-server. A DDS client (walk_server's
# Client) and an HTTP + WebSocket gateway (Boost.Beast, header-only from Debian's libboost-dev)
# serving the page bundled in web/ (npm ci && npm run build, done by setup.sh).
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
add_library(walk_viewer STATIC src/gateway.cpp src/bridge.cpp src/report_replay.cpp)
target_include_directories(walk_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(walk_viewer PUBLIC walk_server walk_engine Boost::boost Threads::Threads nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp)
add_executable(walk-viewer src/main.cpp)
target_link_libraries(walk-viewer PRIVATE walk_viewer CLI11::CLI11)

if(WALK_BUILD_TESTS)
  # The end-to-end test in Debian's headless Chromium (web/test/e2e.mjs, puppeteer-core): needs
  # node, web/node_modules (npm ci) and the bundle (npm run build); setup.sh provides them.
  find_program(WALK_NODE node)
  if(WALK_NODE)
    add_test(NAME viewer_e2e_chromium
             COMMAND ${WALK_NODE} ${PROJECT_SOURCE_DIR}/web/test/e2e.mjs
                     --server $<TARGET_FILE:walk-server> --viewer $<TARGET_FILE:walk-viewer>
                     --cli $<TARGET_FILE:walk-cli> --sim $<TARGET_FILE:walk-sim> --out ${CMAKE_BINARY_DIR}/viewer-e2e)
    set_tests_properties(viewer_e2e_chromium PROPERTIES TIMEOUT 900 LABELS viewer RUN_SERIAL TRUE
      ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/server/config/cyclonedds-loopback.xml")
    # JVRC-1 as published (../shared/robots, not in the repository): loaded and drawn where its
    # pelvis state says; skipped (exit 77) when the folder is absent.
    add_test(NAME viewer_jvrc_chromium
             COMMAND ${WALK_NODE} ${PROJECT_SOURCE_DIR}/web/test/e2e.mjs --draw-only
                     --model ${PROJECT_SOURCE_DIR}/../shared/robots/jvrc_description/urdf/jvrc1.urdf
                     --server $<TARGET_FILE:walk-server> --viewer $<TARGET_FILE:walk-viewer>
                     --cli $<TARGET_FILE:walk-cli> --out ${CMAKE_BINARY_DIR}/viewer-e2e-jvrc)
    set_tests_properties(viewer_jvrc_chromium PROPERTIES TIMEOUT 600 LABELS viewer RUN_SERIAL TRUE SKIP_RETURN_CODE 77
      ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/server/config/cyclonedds-loopback.xml")
  endif()
endif()

# The bundled page beside the other data (walk::dataDir() + "/web"); dist/ exists once bundled.
install(FILES ${PROJECT_SOURCE_DIR}/web/index.html DESTINATION ${CMAKE_INSTALL_DATADIR}/humanoid_walk/web)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/dist DESTINATION ${CMAKE_INSTALL_DATADIR}/humanoid_walk/web
        OPTIONAL FILES_MATCHING PATTERN "*.js" PATTERN "*.css")
