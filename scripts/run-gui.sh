#!/usr/bin/env bash
# Builds and starts the operator GUI on the simulated rig (until the GUI lands: the default experiment).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc)"
if [ -x build/app/coopdyna ]; then
  exec build/app/coopdyna "$@"
fi
exec build/app/coopdyna-cli experiment --maze resources/mazes/paper-two-robots.maze "$@"
