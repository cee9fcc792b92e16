// `coopdyna-cli track`: tracks the robots' colour markers in a video and writes their ground poses
// as CSV.
#pragma once

#include <QStringList>

namespace coopdyna::cli {

int runTrackCommand(const QStringList& args);

} // namespace coopdyna::cli
