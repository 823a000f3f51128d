#!/usr/bin/env bash
# One entry point: install the Debian packages, configure and build, then run a job.
#   bash setup.sh          # set up and build only
#   bash setup.sh demo     # set up, build, run the demo (the main job)
#   bash setup.sh test     # set up, build, run every test
#   bash setup.sh viewer   # set up, build, run walk-server + walk-viewer (the browser view) until Enter
#   bash setup.sh slurm-test  # also install munge + slurm-wlm, run a campaign on a single-node Slurm (root)
# Idempotent: packages already present are not reinstalled; the build is incremental.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
ROOT=$(pwd)
BUILD_DIR=${BUILD_DIR:-"$ROOT/build"}
JOBS=${JOBS:-$(nproc)}

PACKAGES=(
  build-essential cmake pkg-config git
  libbullet-dev libbullet-extras-dev libeigen3-dev libassimp-dev
  cyclonedds-dev cyclonedds-tools liburdfdom-dev libyaml-cpp-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libspdlog-dev can-utils ccache libssl-dev openssl
  libcairo2-dev
  pybind11-dev python3-numpy python3-pytest python3-can
  libboost-dev nodejs chromium
)
# The cluster scheduler of cluster/slurm_test.sh (a single-node Slurm on loopback): `slurm-test` only.
SLURM_PACKAGES=(munge slurm-wlm)
[ "${1:-}" = "slurm-test" ] && PACKAGES+=("${SLURM_PACKAGES[@]}")

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#PACKAGES[@]} packages present"
    return
  fi
  echo "setup: installing ${missing[*]}"
  local SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# The page of walk-viewer (web/, docs/VIEWER.md): its npm packages (three, urdf-loader, uPlot;
# esbuild, puppeteer-core and pngjs for the bundle and the browser test) exactly as
# package-lock.json pins them, then the bundle web/dist/. npm comes with Node.js where Node.js is
# NodeSource's; Debian's own nodejs needs its npm package. No browser is downloaded: the test
# drives Debian's chromium.
build_web() {
  if ! command -v npm >/dev/null 2>&1; then
    local SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO=sudo
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends npm
  fi
  (
    cd "$ROOT/web"
    if [ ! -d node_modules ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
      PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund
    fi
    npm run --silent build
  )
}

build() {
  # ccache (when installed) makes a rebuild in a fresh clone cheap: paths below the checkout are
  # hashed relative to it, so a clone in another folder reuses the same cache entries.
  local launcher=()
  if command -v ccache >/dev/null 2>&1; then
    export CCACHE_BASEDIR="$ROOT" CCACHE_NOHASHDIR=1
    launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
  cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

# The main job: the server demo, then the small robot walks in Bullet, closed loop (LQSI with
# measured-ZMP feedback, stabiliser, whole-body IK per 5 ms cycle), on flat ground and through a 90-degree turn, and the
# adult walks 10 steps; each scenario's expectations are checked and plotted (walk-sim, headless).
# Then the offline chain: both robot models, LQSI vs preview under COG-height change (Fig. 4-25),
# and a 10-step walk planned to joint angles.
run_demo() {
  local out="$BUILD_DIR/demo"
  mkdir -p "$out"
  # The product: walk-server (lockstep, DDS on loopback) walks a route, a block appears on the
  # path mid-walk, the server re-plans (docs/SERVER.md).
  "$BUILD_DIR/clients/walk_demo/walk-demo" --out "$out/server"
  for robot in small adult; do
    "$BUILD_DIR/clients/walk_model/walk-model" "$ROOT/meshes/$robot/$robot.urdf"
    echo
  done
  "$BUILD_DIR/clients/walk_sim/walk-sim" run --out "$out/sim" \
    "$ROOT/scenarios/small_flat_10.yaml" "$ROOT/scenarios/small_turn_90.yaml" "$ROOT/scenarios/adult_flat_10.yaml"
  "$BUILD_DIR/clients/walk_plan/walk-plan" sweep --out "$out"
  "$BUILD_DIR/clients/walk_plan/walk-plan" steps --plan "$ROOT/scenarios/plans/small_flat_10.yaml" \
    --out "$out/small_flat_10.csv" --png "$out/small_flat_10.png" --limbs l_hand,r_hand
  echo "demo: the scenario report and plots are in $out/sim, the offline plots and CSV files in $out"
  run_viewer "${WALK_VIEWER_SECONDS:-}"
}

# The live view (docs/VIEWER.md): walk-server (small robot, real-time clock) and walk-viewer on
# 127.0.0.1:${WALK_VIEWER_PORT:-8080}; prints the page's address with the command token. Runs until
# Enter or Ctrl-C on a terminal; without a terminal for $1 seconds (default 3).
run_viewer() {
  local port=${WALK_VIEWER_PORT:-8080} robot="viewer_demo" url_file
  url_file=$(mktemp)
  "$BUILD_DIR/server/walk-server" --robot "$robot" --model small --clock realtime >"$BUILD_DIR/viewer-server.log" 2>&1 &
  local server_pid=$!
  "$BUILD_DIR/clients/walk_viewer/walk-viewer" --robot "$robot" --model small --listen "127.0.0.1:$port" \
    --url-file "$url_file" >"$BUILD_DIR/viewer.log" 2>&1 &
  local viewer_pid=$!
  for _ in $(seq 100); do [ -s "$url_file" ] && break; sleep 0.1; done
  if [ -s "$url_file" ]; then
    echo "viewer: open $(cat "$url_file") in a browser (without ?token=... the page only watches; docs/VIEWER.md)"
  else
    echo "viewer: walk-viewer did not start, see $BUILD_DIR/viewer.log" >&2
  fi
  if [ -t 0 ] && [ -z "${1:-}" ]; then
    read -r -p "viewer: press Enter to stop the server and the viewer " _ || true
  else
    sleep "${1:-3}"
  fi
  kill "$viewer_pid" "$server_pid" 2>/dev/null || true
  wait "$viewer_pid" "$server_pid" 2>/dev/null || true
  rm -f "$url_file"
}

# All DDS traffic stays on loopback (see docs/ARCHITECTURE.md).
export CYCLONEDDS_URI="file://$ROOT/server/config/cyclonedds-loopback.xml"

install_packages
build_web
build
case "${1:-}" in
  "") ;;
  demo) run_demo ;;
  viewer) run_viewer "${2:-}" ;;
  test)
    (cd "$BUILD_DIR" && ctest --no-tests=error --output-on-failure -j "$JOBS")
    # The Python client (python/tests): pytest starts its own lockstep walk-server.
    # Exit codes: 0 passed; 5 (no tests collected) and every other code fail the job.
    pytest_rc=0
    PYTHONPATH="$BUILD_DIR/python${PYTHONPATH:+:$PYTHONPATH}" WALK_SERVER="$BUILD_DIR/server/walk-server" \
      /usr/bin/python3 -m pytest -q -p no:cacheprovider "$ROOT/python/tests" || pytest_rc=$?
    case $pytest_rc in
      0) ;;
      5) echo "setup: pytest collected no tests in python/tests" >&2; exit 1 ;;
      *) echo "setup: the Python client tests failed (pytest exit code $pytest_rc)" >&2; exit 1 ;;
    esac
    # The scenario suite over DDS: a lockstep walk-server per robot, every scenarios/*.yaml, its
    # expectations checked (scenarios/open/ holds the ones that do not pass yet, see its README).
    "$BUILD_DIR/clients/walk_scenarios/walk-scenarios" --out "$BUILD_DIR/scenario-report" ;;
  slurm-test) bash "$ROOT/cluster/slurm_test.sh" "$BUILD_DIR/clients/walk_sim/walk-sim" ;;
  *) echo "usage: bash setup.sh [demo|test|viewer [SECONDS]|slurm-test]" >&2; exit 2 ;;
esac
