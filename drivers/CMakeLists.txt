# Drivers: the robot's hardware I/O and the threads it needs, outside the pure engine (engine/ has
# no threads and no I/O beyond loading files). One library per driver.
add_subdirectory(can)
