#!/usr/bin/env bash
# The Debian package, by hand (not part of ctest: it installs into /usr as root; docs/INSTALL.md):
#   tests/install/deb_test.sh BUILD_DIR
# BUILD_DIR: a build, for a package to ship configured with -DCMAKE_INSTALL_PREFIX=/usr and the
# default WALK_NATIVE=OFF (the script says when it is not).
# 1. cpack -G DEB -> humanoid-walk_<version>_<arch>.deb;
# 2. apt-get install ./humanoid-walk_*.deb (refuses to run when the package is installed already);
# 3. /usr/bin/walk-server (lockstep, DDS on loopback) + /usr/bin/walk-cli walk a route, and the
#    Python module from /usr walks one too (no build or source tree on PATH / PYTHONPATH);
# 4. apt-get purge: every file the package installed is gone again, dpkg no longer lists it.
set -euo pipefail
build=$(cd "$1" && pwd)
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
fail() { echo "deb_test: FAIL: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || fail "needs root (apt-get install)"
if dpkg-query -W -f='${Status}' humanoid-walk 2>/dev/null | grep -q "install ok installed"; then
  fail "humanoid-walk is installed already; remove it first (apt-get purge humanoid-walk)"
fi
grep -q "^CMAKE_INSTALL_PREFIX:PATH=/usr$" "$build/CMakeCache.txt" ||
  echo "deb_test: note: $build is not configured with -DCMAKE_INSTALL_PREFIX=/usr: the package's programs find /usr/share/humanoid_walk next to /usr/bin, but programs of your own linked against its engine would look in $(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")/share/humanoid_walk"
grep -q "^WALK_NATIVE:BOOL=ON$" "$build/CMakeCache.txt" &&
  echo "deb_test: note: $build has WALK_NATIVE=ON: this package runs only on CPUs with this machine's instruction sets"

echo "== cpack -G DEB"
(cd "$build" && rm -f humanoid-walk_*.deb && cpack -G DEB)
deb=$(ls "$build"/humanoid-walk_*.deb)
dpkg-deb --info "$deb" | grep -E "Package|Version|Architecture|Depends|Recommends|Installed-Size"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$deb" "$work/"

echo "== apt-get install ./$(basename "$deb")"
(cd "$work" && DEBIAN_FRONTEND=noninteractive apt-get install -y "./$(basename "$deb")")
dpkg -L humanoid-walk | sort >"$work/files"
echo "$(wc -l <"$work/files") paths in the package"

echo "== /usr/bin/walk-server + /usr/bin/walk-cli walk a route"
export PATH=/usr/bin:/bin
unset WALK_DATA_DIR PYTHONPATH
export CYCLONEDDS_URI=file:///usr/share/humanoid_walk/server/config/cyclonedds-loopback.xml
robot="deb_$$"
domain=$((1 + $$ % 200))
cd "$work"
walk-server --clock lockstep --model small --robot "$robot" --domain "$domain" >"$work/server.log" 2>&1 &
server=$!
ok=0
for _ in $(seq 1 300); do grep -q "^walk-server: robot" "$work/server.log" && ok=1 && break; sleep 0.1; done
[ $ok -eq 1 ] || { cat "$work/server.log"; kill "$server"; fail "walk-server did not start"; }
head -1 "$work/server.log"
grep -q "data /usr/share/humanoid_walk$" "$work/server.log" || { kill "$server"; fail "walk-server does not use /usr/share/humanoid_walk"; }
set +e
walk-cli --robot "$robot" --domain "$domain" --timeout 30 route 0.3,0,0 0.3,0.2,1.57 --watch | tr '\r' '\n' | grep -v "^t " | tail -5
cli_rc=${PIPESTATUS[0]}
/usr/bin/python3 - "$robot" "$domain" <<'PY'
import sys
import humanoid_walk as hw
print("python module:", hw.__file__)
robot = hw.Client(robot=sys.argv[1], domain_id=int(sys.argv[2]))
robot.route([(0.6, 0.2, 0.0)])
result = robot.wait_for_walk(timeout_s=300)
print(result, "feet at", robot.state().p_WSole.mean(axis=0))
sys.exit(0 if result.completed else 1)
PY
py_rc=$?
set -e
kill -TERM "$server"; wait "$server" || true
tail -2 "$work/server.log"
[ $cli_rc -eq 0 ] || fail "walk-cli route --watch exited with $cli_rc"
[ $py_rc -eq 0 ] || fail "the Python walk exited with $py_rc"

echo "== apt-get purge humanoid-walk"
DEBIAN_FRONTEND=noninteractive apt-get purge -y humanoid-walk
if dpkg-query -W -f='${Status}' humanoid-walk 2>/dev/null | grep -q "installed\|config-files"; then
  fail "dpkg still lists humanoid-walk: $(dpkg-query -W -f='${Status}' humanoid-walk)"
fi
left=0
while read -r f; do
  [ -f "$f" ] && { echo "left behind: $f"; left=1; }
done <"$work/files"
[ -e /usr/share/humanoid_walk ] && { echo "left behind: /usr/share/humanoid_walk"; left=1; }
[ $left -eq 0 ] || fail "files remain after apt-get purge"
echo "deb_test: PASS (installed, walked, removed: no file of the package remains)"
