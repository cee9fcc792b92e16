// `coopdyna-cli bench latency`: the control loop's latency on coopdyna-robotsim, from a camera
// frame's capture to the first radio frame on the wire with commands computed from it.
#pragma once

#include <QCommandLineParser>

namespace coopdyna::cli {

// The options of `bench latency` (added to bench's parser).
QList<QCommandLineOption> latencyBenchOptions();
int runLatencyBench(const QCommandLineParser& p);

} // namespace coopdyna::cli
