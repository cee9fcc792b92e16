// The rig's team as the window sees it (snapshots, typed faults, frames), shared by the simulated
// and the hardware rig.
#pragma once

#include "RigSetup.h"
#include "TeamSnapshot.h"
#include "rig/RigTrialSupervisor.h"

#include <QImage>
#include <QString>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace coopdyna {

inline constexpr qint64 kPublishIntervalMs = 33; // at most 30 snapshots and frames per second
inline constexpr qint64 kPreviewIntervalMs = 66; // the idle camera preview
// A rig checkpoint between steps after any decision, at most once a second (issue 27: before,
// only after a leg ended, so a long first leg kept nothing).
inline constexpr qint64 kRigCheckpointIntervalMs = 1000;
// The decisions per second shown are counted over the last this many milliseconds of the trial
// (less at its start): at 0.4 decisions/s, eight decisions in 20 s.
inline constexpr qint64 kRigDecisionRateWindowMs = 20000;
// Right before each decision the team's checkpoint text is kept (not written) while it is at most
// this big, so that a Stop or Pause mid-drive is checkpointed right before the decision being
// driven (the robots are put back where they stood when it was made, and it is made again).
inline constexpr std::size_t kRigBoundaryCheckpointBytes = 512 * 1024;

// A deep copy of a BGR frame (null for anything else).
QImage toImage(const cv::Mat& bgr);
// "stop", "drive, turn +0.10", "turn -0.30".
std::string commandText(const DriveCommand& c);
// The supervisor's causes that hold, as the window's typed faults (the E-STOP is a state, not a
// fault): tracking names the lost robots, placement names each robot and the cell it belongs in.
std::vector<RunCauseNotice> rigFaults(const rig::RigTrialSupervisor& s);
// Drops "tracking lost" when the camera is gone (the same cause: nothing to track) and lists the
// camera instead, first.
void markCameraGone(TeamSnapshot& snap, const std::string& detail);
// A picture of the rig's team for the views (copy-on-publish, as the grid engine's).
std::shared_ptr<TeamSnapshot> rigSnapshot(const RigSetup& setup, const rig::RigTrialSupervisor& s,
                                          EngineState state, int run,
                                          const std::vector<std::optional<GroundPose>>& lastSeen,
                                          const std::vector<std::optional<GroundPose>>& seenNow,
                                          const std::vector<DriveCommand>& commands, bool linkUp);
// <dir>/run-N-calibration.json (nothing when `json` or `dir` is empty); what went wrong or empty.
QString writeCalibration(const QString& dir, int run, const QByteArray& json);

} // namespace coopdyna
