// The recording's text and the replay (engine/replay): a recorded grid run is re-derived record for
// record, rebuilt exactly at any decision from its checkpoints, and a recording with one record
// altered, torn or malformed is told apart, naming the decision or the line.
#include "experiment/Checkpoint.h"
#include "grid/MazeFormat.h"
#include "replay/RunRecording.h"
#include "replay/RunReplay.h"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

namespace coopdyna::replay {
namespace {

Maze loadMaze(const std::string& name) {
    std::ifstream in(std::string(COOPDYNA_MAZE_DIR) + "/" + name);
    std::stringstream text;
    text << in.rdbuf();
    return parseMaze(text.str(), name);
}

ExperimentConfig teamConfig() {
    ExperimentConfig c;
    c.mode = ExperimentMode::Cooperative;
    c.robots = 3;
    c.trials = 2;
    c.seed = 7;
    c.params.planningSteps = 30;
    c.loss = 0.2; // the channel's stream matters too
    c.noise = 0.05;
    return c;
}

// A grid run recorded as the window's worker records it: a checkpoint due every `every` decisions
// (no time bound), the text of each tick appended.
struct Recorded {
    std::string text;
    std::vector<std::string> stateAfter; // writeCheckpoint after tick k (index k; 0: the start)
};

Recorded recordRun(const Maze& maze, const ExperimentConfig& config, long every) {
    GridExecutor ex(maze, config, 1);
    RunRecording rec(1, false, "{}", CheckpointPolicy{every, 1L << 40, 0}, [] { return 0.5; });
    ex.setObserver(&rec.observer());
    Recorded out;
    out.text = std::string(kRecordingMagic) + "\n";
    out.stateAfter.push_back(writeCheckpoint(ex));
    while (!ex.finished()) {
        ex.tick();
        rec.betweenDecisions(ex);
        out.stateAfter.push_back(writeCheckpoint(ex));
    }
    rec.checkpointNow(ex);
    out.text += rec.take();
    return out;
}

TEST(Replay, AGridRunIsReDerivedRecordForRecordAndEveryCheckpointReproduced) {
    const Maze maze = loadMaze("paper-two-robots.maze");
    const Recorded r = recordRun(maze, teamConfig(), 25);
    const RecordingIndex index = indexRecording(r.text, "recording.log");
    ASSERT_EQ(index.runs.size(), 1u);
    const long decisions = static_cast<long>(r.stateAfter.size()) - 1;
    EXPECT_EQ(static_cast<long>(index.runs[0].decisions.size()), decisions);
    // One every 25 decisions and the end's.
    EXPECT_EQ(static_cast<long>(index.runs[0].checkpoints.size()), (decisions - 1) / 25 + 1);
    RunReplay replay(index, 0, maze, teamConfig(), "recording.log");
    long checkpoints = 0, replayed = 0;
    EXPECT_EQ(replay.verify(&checkpoints, &replayed), "");
    EXPECT_EQ(replayed, decisions);
    EXPECT_EQ(checkpoints, static_cast<long>(index.runs[0].checkpoints.size()));
}

TEST(Replay, TheTeamAtAnyDecisionIsTheRunsOwnStateThereForwardAndBack) {
    const Maze maze = loadMaze("paper-two-robots.maze");
    const Recorded r = recordRun(maze, teamConfig(), 10);
    const RecordingIndex index = indexRecording(r.text, "recording.log");
    RunReplay replay(index, 0, maze, teamConfig(), "recording.log");
    const long last = replay.decisions();
    // Forward, back across checkpoints, to the start, to the end.
    for (long k : {last / 2, 3L, last, 0L, last - 1, 11L, 10L, 9L, 1L}) {
        ASSERT_EQ(replay.seek(k), "") << "decision " << k;
        EXPECT_EQ(writeCheckpoint(replay.executor()), r.stateAfter[static_cast<std::size_t>(k)])
            << "decision " << k;
    }
    // From a checkpoint: at most the interval replayed.
    ASSERT_EQ(replay.seek(last - 3), "");
    ASSERT_EQ(replay.seek(25), "");
    EXPECT_TRUE(replay.lastSeekRestored());
    EXPECT_LE(replay.lastSeekReplayed(), 10);
}

TEST(Replay, OneTransitionAlteredFailsNamingItsDecision) {
    const Maze maze = loadMaze("paper-two-robots.maze");
    const Recorded r = recordRun(maze, teamConfig(), 25);
    // Decision 30's first robot: its action turned round (the replay draws the recorded one).
    const std::size_t line = r.text.find("\nd 30 ");
    ASSERT_NE(line, std::string::npos);
    const std::size_t colon = r.text.find(':', r.text.find(" 1:", line));
    const std::size_t act = r.text.find(':', colon + 1) + 1;
    std::string altered = r.text;
    altered[act] = altered[act] == 'U' ? 'D' : 'U';
    const RecordingIndex index = indexRecording(altered, "recording.log");
    RunReplay replay(index, 0, maze, teamConfig(), "recording.log");
    const std::string difference = replay.verify();
    EXPECT_NE(difference.find("decision 30 (recording.log:"), std::string::npos) << difference;
    EXPECT_NE(difference.find("the moves differ"), std::string::npos) << difference;
    // A seek through it says so too, and one before it does not.
    EXPECT_EQ(replay.seek(29), "");
    EXPECT_NE(replay.seek(31).find("decision 30"), std::string::npos);
}

TEST(Replay, ALearningRecordAlteredFailsNamingItsDecisionAndRobot) {
    const Maze maze = loadMaze("paper-two-robots.maze");
    const Recorded r = recordRun(maze, teamConfig(), 25);
    // The first leg's end, dropped from its learning record ("l R e ...").
    std::size_t lineStart = 0;
    for (std::size_t at = r.text.find("\nl "); at != std::string::npos;
         at = r.text.find("\nl ", at + 1)) {
        const std::size_t end = r.text.find('\n', at + 1);
        const std::string line = r.text.substr(at + 1, end - at - 1);
        const std::size_t e = line.find(' ', 2);
        if (e != std::string::npos && line.compare(e, 3, " e ") == 0) {
            lineStart = at + 1;
            break;
        }
    }
    ASSERT_GT(lineStart, 0u);
    std::string altered = r.text;
    altered.erase(altered.find(" e ", lineStart), 2);
    const std::string robot =
        altered.substr(lineStart + 2, altered.find(' ', lineStart + 2) - lineStart - 2);
    const RecordingIndex index = indexRecording(altered, "recording.log");
    RunReplay replay(index, 0, maze, teamConfig(), "recording.log");
    const std::string difference = replay.verify();
    EXPECT_NE(difference.find("robot " + robot + " learned otherwise"), std::string::npos)
        << difference;
    EXPECT_EQ(difference.rfind("decision ", 0), 0u) << difference;
}

TEST(Replay, ACheckpointAlteredFailsNamingItsDecisionLineAndColumn) {
    const Maze maze = loadMaze("paper-two-robots.maze");
    const Recorded r = recordRun(maze, teamConfig(), 25);
    // The checkpoint of decision 50: robot 2's random stream, one digit changed (same length).
    const std::size_t block = r.text.find("\nc 50 ");
    ASSERT_NE(block, std::string::npos);
    const std::size_t rng = r.text.find("\nrng ", r.text.find("\nrobot 2 ", block));
    std::string altered = r.text;
    char& digit = altered[rng + 5];
    digit = digit == '1' ? '2' : '1';
    const RecordingIndex index = indexRecording(altered, "recording.log");
    RunReplay replay(index, 0, maze, teamConfig(), "recording.log");
    const std::string difference = replay.verify();
    EXPECT_NE(difference.find("decision 50 ("), std::string::npos) << difference;
    EXPECT_NE(difference.find("the checkpoint is not reproduced: checkpoint line "),
              std::string::npos)
        << difference;
    EXPECT_NE(difference.find("column 5"), std::string::npos) << difference;
}

TEST(Replay, ATornTailIsLeftOutAndAMalformedRecordNamesItsLineAndColumn) {
    const Maze maze = loadMaze("paper-two-robots.maze");
    const Recorded r = recordRun(maze, teamConfig(), 25);
    // Cut inside the last checkpoint block, then inside a line.
    const std::size_t lastBlock = r.text.rfind("\nc ");
    const std::string torn = r.text.substr(0, lastBlock + 40);
    const RecordingIndex index = indexRecording(torn, "recording.log");
    EXPECT_EQ(index.wholeBytes, lastBlock + 1);
    EXPECT_EQ(wholeRecordBytes(torn), lastBlock + 1);
    EXPECT_EQ(wholeRecordBytes(r.text), r.text.size());
    const std::size_t d = r.text.find("\nd 5 ");
    EXPECT_EQ(wholeRecordBytes(r.text.substr(0, d + 4)), d + 1);

    std::string bad = r.text;
    const std::size_t line = bad.find("\nd 7 ");
    bad.replace(line + 3, 1, "x");
    const long lineNumber =
        static_cast<long>(std::count(bad.begin(), bad.begin() + line, '\n')) + 2;
    try {
        indexRecording(bad, "recording.log");
        FAIL() << "a malformed decision was read";
    } catch (const RecordingError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(
                      "recording.log:" + std::to_string(lineNumber) + ":3: bad decision 'x'", 0),
                  0u)
            << e.what();
    }
    EXPECT_THROW(indexRecording("coopdyna-checkpoint 2\n", "f"), RecordingError);
    EXPECT_THROW(indexRecording(std::string(kRecordingMagic) + "\nd 1 0.0\n", "f"),
                 RecordingError); // a decision before any run record
}

// Issue 29's worlds that change: an operator's edit is recorded ('m', the new maze) and made again
// by the replay at the same point; a scripted change is the config's and re-derived.
TEST(Replay, AMazeChangedDuringTheRunIsMadeAgainAtItsDecision) {
    const Maze maze = loadMaze("paper-two-robots.maze");
    ExperimentConfig config = teamConfig();
    Maze scripted = maze;
    GridExecutor ex(maze, config, 1);
    RunRecording rec(1, false, "{}", CheckpointPolicy{15, 1L << 40, 0}, [] { return 0.0; });
    ex.setObserver(&rec.observer());
    std::string text = std::string(kRecordingMagic) + "\n";
    std::vector<std::string> states{writeCheckpoint(ex)};
    bool changed = false;
    while (!ex.finished()) {
        if (ex.ticks() >= 20 && !changed) {
            // Walls on the first free cells nobody stands on and no home or goal is.
            Maze next = ex.maze();
            int walls = 0;
            for (int i = 0; i < next.shape().cellCount() && walls < 3; ++i) {
                Maze trial = next;
                trial.setObstacle(next.shape().cellAt(i), true);
                if (!next.isObstacle(next.shape().cellAt(i)) && !ex.changeProblem(trial)) {
                    next = trial;
                    ++walls;
                }
            }
            ASSERT_EQ(walls, 3);
            ex.changeMaze(next);
            changed = true;
        }
        ex.tick();
        rec.betweenDecisions(ex);
        states.push_back(writeCheckpoint(ex));
    }
    text += rec.take();
    ASSERT_NE(text.find("\nm 20 "), std::string::npos);
    const RecordingIndex index = indexRecording(text, "recording.log");
    RunReplay replay(index, 0, maze, config, "recording.log");
    ASSERT_EQ(replay.verify(), "");
    for (long k : {19L, 21L, 40L, 5L, static_cast<long>(states.size()) - 1, 22L}) {
        ASSERT_EQ(replay.seek(k), "") << k;
        EXPECT_EQ(writeCheckpoint(replay.executor()), states[static_cast<std::size_t>(k)]) << k;
    }
    // Without the change record the replay is the unchanged world's, and says where it parts.
    std::string without = text;
    const std::size_t m = without.find("\nm 20 ");
    const std::size_t header = without.find('\n', m + 1);
    const std::size_t bytes =
        std::stoul(without.substr(m + 6, header - m - 6)
                       .substr(without.substr(m + 6, header - m - 6).find(' ') + 1));
    without.erase(m + 1, header - m + bytes + 1);
    const RecordingIndex cut = indexRecording(without, "recording.log");
    RunReplay unchanged(cut, 0, maze, config, "recording.log");
    EXPECT_NE(unchanged.verify().find("decision "), std::string::npos);
}

TEST(Replay, CheckpointsWaitUntilTheirTimeShareAllowsThem) {
    const Maze maze = loadMaze("paper-two-robots.maze");
    GridExecutor ex(maze, teamConfig(), 1);
    // Due every decision, but only once 1e9 times the last one's cost has passed: one only.
    RunRecording rec(1, false, "{}", CheckpointPolicy{1, 1L << 40, 1e9});
    ex.setObserver(&rec.observer());
    rec.checkpointNow(ex);
    for (int i = 0; i < 20; ++i) {
        ex.tick();
        EXPECT_FALSE(rec.betweenDecisions(ex));
    }
    EXPECT_EQ(rec.checkpoints(), 1);
}

} // namespace
} // namespace coopdyna::replay
