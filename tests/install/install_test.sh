#!/usr/bin/env bash
# The install test (ctest install_find_package; docs/INSTALL.md):
#   install_test.sh BUILD_DIR CONSUMER_SOURCE_DIR
# 1. cmake --install BUILD_DIR into a temporary prefix;
# 2. the installed CMake package and pkg-config file name neither the source nor the build tree;
# 3. builds the consumer project (tests/install/consumer) with find_package(humanoid_walk) and only
#    the prefix on CMAKE_PREFIX_PATH, and examples/walk_route.cpp with pkg-config only;
# 4. runs the consumer against the prefix's walk-server (lockstep, DDS on loopback), with
#    WALK_DATA_DIR unset and PATH = the prefix and the system: the server reports the prefix's data
#    folder, the consumer loads the installed robot, walks a route and checks where it ended.
set -euo pipefail
build=$(cd "$1" && pwd)
consumer_src=$(cd "$2" && pwd)
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source_tree=$(cd "$here/../.." && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/humanoid_walk_install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"
unset WALK_DATA_DIR
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }

echo "== install into $prefix"
cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
echo "$(grep -c Installing "$tmp/install.log") files installed"
for f in bin/walk-server bin/walk-cli share/humanoid_walk/meshes/small/small.urdf share/humanoid_walk/scenarios \
         share/humanoid_walk/server/config/cyclonedds-loopback.xml share/humanoid_walk/clients/can_tools/config/small.yaml \
         include/walk/client/walk_client.hpp include/walk/model/urdf_loader.hpp include/walk/hw/robot_interface.hpp \
         include/walk/can/can_motors.hpp; do
  [ -e "$prefix/$f" ] || fail "$f is not installed"
done
libdir=$(dirname "$(find "$prefix" -name 'libhumanoid_walk_client.so' | head -1)")
[ -d "$libdir" ] || fail "libhumanoid_walk_client.so is not installed"
config=$(find "$prefix" -name humanoid_walkConfig.cmake | head -1)
[ -n "$config" ] || fail "humanoid_walkConfig.cmake is not installed"
pc_dir=$(dirname "$(find "$prefix" -name humanoid_walk_client.pc | head -1)")
if grep -rl -e "$source_tree" -e "$build" "$(dirname "$config")" "$pc_dir"; then
  fail "the installed package names the source or build tree (files above)"
fi

echo "== the consumer project, find_package(humanoid_walk) from the prefix only"
export PATH="$prefix/bin:/usr/local/bin:/usr/bin:/bin"
cmake -S "$consumer_src" -B "$tmp/consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$tmp/consumer-configure.log" || { cat "$tmp/consumer-configure.log"; fail "configure"; }
grep -q "humanoid_walk_DIR:PATH=$prefix/" "$tmp/consumer/CMakeCache.txt" || fail "humanoid_walk was not found in the prefix"
cmake --build "$tmp/consumer" -j 2 >"$tmp/consumer-build.log" || { cat "$tmp/consumer-build.log"; fail "build"; }
# ldd's output first: with pipefail, `ldd | grep -q` fails when grep stops reading early (SIGPIPE).
libs=$(ldd "$tmp/consumer/consumer")
grep humanoid_walk_client <<< "$libs"
grep -q "$prefix/.*libhumanoid_walk_client" <<< "$libs" || fail "the consumer does not load the prefix's client library"

echo "== examples/walk_route.cpp with pkg-config only"
PKG_CONFIG_PATH="$pc_dir" pkg-config --cflags --libs humanoid_walk_client
# shellcheck disable=SC2046
g++ -std=c++20 -O1 "$source_tree/examples/walk_route.cpp" -o "$tmp/walk-route-pc" \
  $(PKG_CONFIG_PATH="$pc_dir" pkg-config --cflags --libs humanoid_walk_client) -Wl,-rpath,"$libdir" || fail "pkg-config build"

echo "== run against the prefix's walk-server"
export CYCLONEDDS_URI="file://$prefix/share/humanoid_walk/server/config/cyclonedds-loopback.xml"
set +e
(cd "$tmp" && bash "$here/with_server.sh" "$prefix/bin/walk-server" -- "$tmp/consumer/consumer") 2>&1 | tee "$tmp/run.log"
rc=${PIPESTATUS[0]}
set -e
grep -q "^walk-server: robot .*, data $prefix/share/humanoid_walk$" "$tmp/run.log" ||
  fail "the installed walk-server does not use the prefix's data folder"
[ "$rc" -eq 0 ] || fail "the consumer's walk (exit $rc)"
(cd "$tmp" && bash "$here/with_server.sh" "$prefix/bin/walk-server" -- "$tmp/walk-route-pc" 0.2,0,0) || fail "the pkg-config example's walk"
echo "install_test: PASS"
