#!/usr/bin/env bash
# Builds and runs the tests under the sanitizers (docs/reliability.md):
#   asan: AddressSanitizer + UndefinedBehaviorSanitizer, the whole test suite;
#   tsan: ThreadSanitizer, the threaded tests (capture, radio, rig runner, engine worker, UI signals).
# Usage: scripts/sanitizers.sh [asan|tsan|all] [JOBS]   (default: all, 1 job)
# Qt, OpenCV and the system libraries are not built with the sanitizers; the suppression files in
# scripts/sanitizers/ hold only findings inside them, each with the reason it is there.
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
jobs=${2:-1}
supp=$PWD/scripts/sanitizers

run_asan() {
  local start=$SECONDS
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
  # detect_leaks: Qt's and fontconfig's process-lifetime caches are listed in lsan.supp.
  ASAN_OPTIONS=suppressions=$supp/asan.supp:detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1 \
  LSAN_OPTIONS=suppressions=$supp/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  QT_QPA_PLATFORM=offscreen \
    ctest --preset asan -j "$jobs" --timeout 900
  echo "sanitizers: asan passed in $((SECONDS - start)) s"
}

run_tsan() {
  local start=$SECONDS
  cmake --preset tsan >/dev/null
  local targets=(vision_tests radio_tests rig_tests integration_tests reliability_tests)
  [ -f tests/widgets/EngineWorkerTest.cpp ] && targets+=(EngineWorkerTest RigStationTest RigSessionLifecycleTest MazeChangeDuringRunTest RigRunContinuityTest RunSessionTest)
  cmake --build --preset tsan -j "$jobs" --target "${targets[@]}"
  # Threaded tests only: capture (vision), radio worker, rig runner, the rig's planning thread
  # (RigAutoPlanning), engine worker, the simulated station
  # rig's thread (widgets.RigStationTest, widgets.RigSessionLifecycleTest), UI signals.
  # The E-STOP test asserts the frames' order only (its latency is `bench estop`'s), so it runs too.
  TSAN_OPTIONS=suppressions=$supp/tsan.supp:halt_on_error=1:second_deadlock_stack=1:ignore_noninstrumented_modules=1 \
  QT_QPA_PLATFORM=offscreen \
    ctest --preset tsan -j "$jobs" --timeout 900 \
      -R '^(VideoCaptureSource|SimulatedCameraSource|RadioWorkerPty|RadioPacing|PtyRigTrial|SimulatedRigRunner|SimulatedRigTrial|RigAutoPlanning|RobotSimProcess|MjpegServer|RigFault|HardwareRig|widgets\.(EngineWorkerTest|RigStationTest|RigSessionLifecycleTest|MazeChangeDuringRunTest|RigRunContinuityTest|RunSessionTest))'
  echo "sanitizers: tsan passed in $((SECONDS - start)) s"
}

case $which in
  asan) run_asan ;;
  tsan) run_tsan ;;
  all) run_asan; run_tsan ;;
  *) echo "usage: $0 [asan|tsan|all] [JOBS]" >&2; exit 2 ;;
esac
