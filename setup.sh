#!/usr/bin/env bash
# One entry point: install the Debian packages, configure and build, then run a job.
#   bash setup.sh          # set up and build only
#   bash setup.sh demo     # set up, build, run the demo (the main job)
#   bash setup.sh test     # set up, build, run every test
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
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libspdlog-dev can-utils
)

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

build() {
  cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

# The main job. Until the walking server exists (issue 6): both robot models, then the LQSI
# pattern generator against the preview controller under COG-height change (Fig. 4-25), then
# a 10-step walk of the small robot planned to joint angles (gait, LQSI, whole-body IK).
run_demo() {
  local out="$BUILD_DIR/demo"
  mkdir -p "$out"
  for robot in small adult; do
    "$BUILD_DIR/clients/walk_model/walk-model" "$ROOT/meshes/$robot/$robot.urdf"
    echo
  done
  "$BUILD_DIR/clients/walk_plan/walk-plan" sweep --out "$out"
  "$BUILD_DIR/clients/walk_plan/walk-plan" steps --plan "$ROOT/scenarios/plans/small_flat_10.yaml" \
    --out "$out/small_flat_10.csv" --png "$out/small_flat_10.png" --limbs l_hand,r_hand
  echo "demo: plots and CSV files are in $out"
}

# All DDS traffic stays on loopback (see docs/ARCHITECTURE.md).
export CYCLONEDDS_URI="file://$ROOT/server/config/cyclonedds-loopback.xml"

install_packages
build
case "${1:-}" in
  "") ;;
  demo) run_demo ;;
  test) cd "$BUILD_DIR" && exec ctest --no-tests=error --output-on-failure -j "$JOBS" ;;
  *) echo "usage: bash setup.sh [demo|test]" >&2; exit 2 ;;
esac
