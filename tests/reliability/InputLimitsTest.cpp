// The size limits of docs/reliability.md: every reader refuses an input file over 16 MiB before it
// parses it, naming the file and the limit, and the CLI refuses more than 64 robots; nothing is
// written.
#include "files/ExperimentCheckpointFile.h"
#include "files/MazeFile.h"
#include "files/TextFileReader.h"
#include "rig/RigConfigFile.h"
#include "support/CliProcess.h"
#include "vision/CalibrationFile.h"
#include "vision/RobotMarkerConfig.h"

#include <QFile>
#include <QTemporaryDir>
#include <functional>
#include <gtest/gtest.h>

using namespace coopdyna;

namespace {

// A file of `bytes` bytes: maze rows of '.', so that a reader that got past the size check would
// find something to parse.
QString fileOfSize(const QTemporaryDir& dir, const QString& name, qint64 bytes) {
    const QString path = dir.filePath(name);
    QFile f(path);
    EXPECT_TRUE(f.open(QIODevice::WriteOnly));
    const QByteArray row = QByteArray(1023, '.') + '\n';
    for (qint64 left = bytes; left > 0; left -= row.size())
        f.write(row.left(static_cast<qsizetype>(std::min<qint64>(left, row.size()))));
    f.close();
    EXPECT_EQ(QFileInfo(path).size(), bytes);
    return path;
}

// Each reader of a user's file, as the error it gives for `path` (empty when it accepts the file).
const std::vector<std::pair<const char*, std::function<std::string(const QString&)>>>& readers() {
    static const std::vector<std::pair<const char*, std::function<std::string(const QString&)>>>
        all = {
            {"maze", [](const QString& p) { return loadMazeFile(p).error; }},
            {"calibration", [](const QString& p) { return loadCalibrationFile(p).error; }},
            {"robot markers", [](const QString& p) { return loadRobotMarkerConfig(p).error; }},
            {"rig config",
             [](const QString& p) { return rig::loadRobotsConfig(p).error.toStdString(); }},
            {"checkpoint",
             [](const QString& p) {
                 try {
                     loadExperimentCheckpoint(p);
                 } catch (const ExperimentCheckpointError& e) {
                     return std::string(e.what());
                 }
                 return std::string();
             }},
        };
    return all;
}

} // namespace

TEST(InputLimits, EveryReaderRefusesAFileOverSixteenMiBNamingItAndTheLimit) {
    QTemporaryDir dir;
    const QString over = fileOfSize(dir, "over.txt", kMaxInputFileBytes + 1);
    const QString at = fileOfSize(dir, "at.txt", kMaxInputFileBytes);
    const std::string limit = ": larger than the limit of 16 MiB";
    for (const auto& [what, read] : readers()) {
        EXPECT_EQ(read(over), over.toStdString() + limit) << what;
        // One byte less is parsed (and refused for what it holds, not for its size).
        const std::string atLimit = read(at);
        EXPECT_FALSE(atLimit.empty()) << what;
        EXPECT_EQ(atLimit.find("larger than the limit"), std::string::npos)
            << what << ": " << atLimit;
        EXPECT_EQ(atLimit.rfind(at.toStdString(), 0), 0u) << what << ": " << atLimit;
    }
}

TEST(InputLimits, TheCliRefusesAnOverSizedMazeAndMoreThanSixtyFourRobotsWritingNothing) {
    QTemporaryDir dir;
    const QString over = fileOfSize(dir, "over.maze", kMaxInputFileBytes + 1);
    const QString csv = dir.filePath("legs.csv");
    auto r = coopdyna::testing::runCli({"experiment", "--maze", over, "--csv", csv});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains(over + ": larger than the limit of 16 MiB")) << r.err.toStdString();
    EXPECT_FALSE(QFile::exists(csv));

    const QString maze = coopdyna::testing::mazePath("dyna-maze.maze");
    for (const char* robots : {"65", "0", "1000"}) {
        r = coopdyna::testing::runCli(
            {"experiment", "--maze", maze, "--robots", robots, "--csv", csv});
        EXPECT_EQ(r.exitCode, 2) << robots;
        EXPECT_TRUE(r.err.contains("robots") && r.err.contains("1..64"))
            << robots << ": " << r.err.toStdString();
        EXPECT_FALSE(QFile::exists(csv));
    }
    r = coopdyna::testing::runCli({"run", "--maze", maze, "--robots", "65", "--time-scale", "0"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("64")) << r.err.toStdString();
}
