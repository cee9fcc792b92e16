#!/usr/bin/env bash
# Issue 26's window check: the operator window (app/gui) holds one RunSession and asks the running
# backend's traits; it has no grid/rig branch. Prints every line of app/gui's sources (comments
# left out) that names a concrete backend or rig, or asks which kind of run is in use; the only
# lines allowed are the tests' accessors, marked "tests' accessor".
# Usage: tests/run-layer/check-window-backends.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
pattern='\b(GridBackend|RigBackend|EngineWorker|HardwareRig|SimulatedStationRig|SimulatedRig)\b|\bonRig\b|hardware\(\)|SessionKind::(Grid|Rig)'
found=0
for file in app/gui/*.cpp app/gui/*.h; do
  hits=$(sed -E -e 's#(^|[[:space:]])//.*$##' "$file" | grep -nP "$pattern" |
    grep -v "tests' accessor" || true)
  # RigBackendSettings: the options that build the station's rig (GuiOptions -> RunSession).
  hits=$(echo "$hits" | grep -vP '^\d+:\s+RigBackendSettings rigSettings;$' | sed '/^$/d' || true)
  if [ -n "$hits" ]; then
    echo "$file names a backend:"
    echo "$hits" | sed 's/^/  /'
    found=$((found + 1))
  fi
done
if [ $found -gt 0 ]; then
  echo "window backends: $found files of app/gui name a backend instead of asking the session"
  exit 1
fi
echo "window backends: app/gui asks the RunSession's traits; no grid/rig branch"
