// The larger-world study's charts (docs/study.md) from sweep CSVs: steps per trial, first-trip
// speed-up and deadlocks against robot count, speed-up against channel loss.
#pragma once

#include <QString>
#include <QStringList>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace coopdyna::cli {

// One team setting of a sweep, averaged over its runs and robots.
struct StudyGroup {
    std::string maze; // the sweep's maze label
    int rows = 0;
    int cols = 0;
    std::string planner;
    double gamma = 0;
    double loss = 0;
    int robots = 1;
    int runs = 0;
    std::vector<double> stepsPerTrial;     // trial t at [t-1]: mean over runs, robots and legs
    std::vector<double> deadlocksPerTrial; // mean over runs and robots of the trial's deadlocks
    double firstTrip = 0;                  // trial 1's forward leg, mean over runs and robots
    double teamFirstTrip =
        0; // the team's first arrival: per run the fastest robot's first trip, mean over runs
};

// Reads sweep CSVs (docs/sweeps.md); throws BadInput naming FILE:LINE for a malformed row.
std::vector<StudyGroup> readStudy(const QStringList& csvFiles);

// Writes PREFIXsteps.png, PREFIXspeedup.png, PREFIXdeadlocks.png and (when the data vary the loss)
// PREFIXloss.png into `outDir`, prints the summary table to stdout; returns the files written.
QStringList renderStudyFigures(const QStringList& csvFiles, const QString& outDir,
                               const QString& prefix);

} // namespace coopdyna::cli
