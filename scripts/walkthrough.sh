#!/usr/bin/env bash
# The operator walkthrough on a real X server: Xvfb and the xcb platform (not offscreen), against
# coopdyna-robotsim (tests/widgets/OperatorWalkthroughTest.cpp: a trial, Pause and Resume, robotsim
# killed, the state label and the banner, robotsim restarted, the placement step, E-STOP with a menu
# open, the trial finished, Stop and the session resumed at the decision it stopped at).
# Then the replay window driven by mouse and keyboard (tests/widgets/ReplayWalkthroughTest.cpp).
# Saves its screenshots into SHOTS_DIR (default build/walkthrough); with --refresh-docs into
# docs/images, which holds the ones the docs show.
#   scripts/walkthrough.sh [--build-dir DIR] [--refresh-docs]
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
shots=${SHOTS_DIR:-}
while [ $# -gt 0 ]; do
  case $1 in
    --build-dir) build=$2; shift 2 ;;
    --refresh-docs) shots=docs/images; shift ;;
    *) echo "walkthrough.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
shots=${shots:-$build/walkthrough}
mkdir -p "$shots"
test_binary=$build/tests/widgets/OperatorWalkthroughTest
replay_binary=$build/tests/widgets/ReplayWalkthroughTest
cmake --build "$build" --target OperatorWalkthroughTest ReplayWalkthroughTest coopdyna-robotsim -j "$(nproc)"
command -v xvfb-run >/dev/null || { echo "walkthrough.sh: xvfb-run is missing (scripts/setup-debian.sh)" >&2; exit 2; }
COOPDYNA_SHOTS_DIR=$(realpath "$shots") QT_QPA_PLATFORM=xcb \
  xvfb-run -a -s "-screen 0 1600x1000x24" "$test_binary"
COOPDYNA_SHOTS_DIR=$(realpath "$shots") QT_QPA_PLATFORM=xcb \
  xvfb-run -a -s "-screen 0 1600x1000x24" "$replay_binary"
ls -l "$shots"/walkthrough-*.png "$shots"/replay-*.png
