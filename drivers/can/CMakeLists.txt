# walk_can (humanoid_walk::can; docs/CAN.md): CAN transports (SocketCAN, the user-space SEQPACKET
# bus with its hub thread, hub_link), poll loops and the wall clock of the CANopen master (NMT,
# SYNC, PDO, SDO, heartbeat, EMCY), CanMotors behind hw::MotorInterface, the motor-node emulator
# (Fig. 7-4) with its threads and DC motor model, BulletJointPlant (the emulated nodes drive a
# simulated robot's world), candump log. The frame codecs, the object dictionary and the bus-load
# arithmetic (frame, canopen, sdo, bus_load, can_config) are pure and stay beside the protocol
# they encode (include/walk/can/).
find_package(Threads REQUIRED)
file(GLOB_RECURSE WALK_CAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(walk_can STATIC ${WALK_CAN_SOURCES})
target_include_directories(walk_can PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(walk_can PUBLIC Eigen3::Eigen walk_model walk_hw walk_sim yaml-cpp Threads::Threads)

# Install: humanoid_walk::can under lib/humanoid_walk/, its headers under include/walk/can/.
set_target_properties(walk_can PROPERTIES EXPORT_NAME can)
install(TARGETS walk_can EXPORT humanoid_walkTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}/humanoid_walk)
install(DIRECTORY include/walk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
