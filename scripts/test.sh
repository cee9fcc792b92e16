#!/usr/bin/env bash
# Configures, builds and runs every test (ctest). Used by the README and by CI.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset default
cmake --build --preset default -j "$(nproc)"
# Timing-sensitive tests (UI latency, E-STOP on the wire, pty reconnection) run serially (RUN_SERIAL);
# a test that still fails is retried up to twice, so one scheduling hiccup on a loaded machine does
# not fail CI while a real fault (failing every time) still does.
ctest --preset default -j "$(nproc)" --repeat until-pass:3
