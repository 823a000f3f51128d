#pragma once
// Where the shipped data lives at run time: robot descriptions and meshes (meshes/), scenarios
// (scenarios/), the server's and the CAN tools' configuration (server/config/,
// clients/can_tools/config/). The folder has the layout of the source tree.
#include <string>

namespace walk {

// The first of:
//   1. $WALK_DATA_DIR, when set and not empty (an override, used as given);
//   2. <prefix>/share/humanoid_walk, when the running executable (/proc/self/exe) is
//      <prefix>/<dir>/<name> and that folder exists: an installed copy (cmake --install, the .deb);
//   3. the source tree the engine was built from, when it exists: the build tree;
//   4. <install prefix>/share/humanoid_walk as configured at build time (a program of your own
//      linked against an installed engine).
// No trailing slash.
std::string dataDir();

}  // namespace walk
