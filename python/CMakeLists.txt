# The Python module humanoid_walk (pybind11 from Debian: pybind11-dev; docs/CLIENT.md, "Python"):
# the client library's objects linked in, so the module needs only libddsc at run time.
# Tests: python/tests (pytest, run by `bash setup.sh test` after ctest).
find_package(pybind11 CONFIG REQUIRED)
find_package(CycloneDDS REQUIRED)
# NO_EXTRAS: no LTO (a serial LTRANS link on a shared machine), the symbols hidden below.
pybind11_add_module(humanoid_walk_python MODULE NO_EXTRAS humanoid_walk.cpp)
set_target_properties(humanoid_walk_python PROPERTIES OUTPUT_NAME humanoid_walk
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(humanoid_walk_python PRIVATE walk_client_objects CycloneDDS::ddsc)
# Debian's folder for modules of every Python 3 version (on sys.path of /usr/bin/python3 when the
# prefix is /usr, e.g. the .deb); for another prefix add <prefix>/lib/python3/dist-packages to PYTHONPATH.
set(WALK_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "Install folder of the Python module (below the prefix)")
install(TARGETS humanoid_walk_python LIBRARY DESTINATION ${WALK_PYTHON_INSTALL_DIR})
