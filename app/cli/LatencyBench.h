// `coopdyna-cli bench latency` and `bench estop`: the control loop's latency on coopdyna-robotsim,
// from a camera frame's capture to the first radio frame on the wire with commands computed from
// it; and the E-STOP's, from the call to its stop frame on the wire.
#pragma once

#include <QCommandLineParser>

namespace coopdyna::cli {

// The options of `bench latency` (added to bench's parser).
QList<QCommandLineOption> latencyBenchOptions();
int runLatencyBench(const QCommandLineParser& p);
// The real radio worker on a pty pair: --engagements E-STOPs at different phases of the pacer.
int runEmergencyStopBench(const QCommandLineParser& p);

} // namespace coopdyna::cli
