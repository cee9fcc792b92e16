#include "cli/ExperimentCommand.h"

#include "cli/CliSupport.h"
#include "cli/LearnerOptions.h"
#include "cli/RunCheckpoint.h"
#include "cli/WorldChangeOption.h"
#include "experiment/Checkpoint.h"
#include "experiment/GridExecutor.h"
#include "experiment/TrialStatistics.h"
#include "files/ExperimentCheckpointFile.h"
#include "files/LegsCsv.h"
#include "files/MazeFile.h"
#include "files/TextFileReader.h"

#include <QFile>
#include <algorithm>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

namespace coopdyna::cli {

namespace {

// A CSV file written row by row; each row is flushed so that a crash loses no finished leg.
class CsvWriter {
public:
    // `append`: continue a file kept by --resume (no header).
    CsvWriter(const QString& path, const char* header, bool flushRows, bool append = false)
        : file_(path), flushRows_(flushRows) {
        const auto mode = append ? QIODevice::WriteOnly | QIODevice::Append
                                 : QIODevice::WriteOnly | QIODevice::Truncate;
        if (!file_.open(mode | QIODevice::Text))
            throw BadInput(path.toStdString() +
                           ": cannot write: " + file_.errorString().toStdString());
        if (!append) row(header);
    }
    void row(const std::string& line) {
        file_.write(line.data(), static_cast<qint64>(line.size()));
        file_.write("\n", 1);
        if (flushRows_) file_.flush();
    }
    // Rows already joined, each ending in a newline (one run's, with --jobs).
    void rows(const std::string& text) {
        file_.write(text.data(), static_cast<qint64>(text.size()));
        if (flushRows_) file_.flush();
    }

private:
    QFile file_;
    bool flushRows_;
};

// --checkpoint FILE: written atomically (QSaveFile) at the start of each run and after every tick
// in which a leg ended, so a kill leaves either the previous or the new checkpoint, never half of
// one. It counts the CSV rows written up to that tick; rows written after it (a kill between the
// row's flush and the checkpoint's commit, or a torn last line) are cut off on --resume, and the
// resumed run writes them again: the run is deterministic, so they come out the same
// (docs/reliability.md).
//
// Loads the checkpoint and keeps the CSV's counted rows (files/ExperimentCheckpointFile.h, shared
// with the GUI's --resume SESSION); bad input is exit code 2.
// The rows of --trace, and the note on a capped leg (stderr); --csv is files/LegsCsv.h.
std::string traceCsvRow(const TraceRecord& t) {
    return std::to_string(t.run) + "," + std::to_string(t.tick) + "," + std::to_string(t.robot) +
           "," + std::to_string(t.from.row) + "," + std::to_string(t.from.col) + "," +
           std::string(t.action ? actionName(*t.action) : "wait") + "," + std::to_string(t.to.row) +
           "," + std::to_string(t.to.col) + "," + (t.deadlock ? "deadlock" : "policy");
}

std::string cappedLegNote(const LegRecord& leg, int maxSteps) {
    return "run " + std::to_string(leg.run) + " robot " + std::to_string(leg.robot) + " trial " +
           std::to_string(leg.trial) + " " + legName(leg.leg) + " leg: reached --max-steps " +
           std::to_string(maxSteps) + "; the robot's run ends here\n";
}

// One run's output, held until the runs before it are written (--jobs N).
struct RunOutput {
    std::vector<LegRecord> legs;
    std::string csv, trace, notes, reward;
    std::vector<long> changedAt; // the team's real steps at which each scripted change applied
    std::vector<long> arrivals;  // the team's real steps at each goal arrival (reward 1)
};

// --reward-csv: one row per reward (a forward leg that reached the goal), with the team's real
// steps then and the robot's and the team's cumulative reward.
constexpr const char* kRewardCsvHeader = "run,step,robot,trial,team_reward";

std::string rewardCsvRow(const LegRecord& leg, long step, long total) {
    return std::to_string(leg.run) + "," + std::to_string(step) + "," + std::to_string(leg.robot) +
           "," + std::to_string(leg.trial) + "," + std::to_string(total);
}

bool rewarded(const LegRecord& leg) {
    return leg.leg == Leg::Forward && !leg.capped;
}

RunOutput runBuffered(const Maze& maze, const ExperimentConfig& config, int run, bool csv,
                      bool trace) {
    // (--reward-csv rows are always collected: a few per leg.)
    RunOutput o;
    GridExecutor executor(maze, config, run);
    executor.onLegEnded = [&](const LegRecord& leg) {
        o.legs.push_back(leg);
        if (csv) o.csv += legsCsvRow(leg) + "\n";
        if (leg.capped) o.notes += cappedLegNote(leg, config.maxSteps);
        if (rewarded(leg)) {
            o.arrivals.push_back(executor.realSteps());
            o.reward +=
                rewardCsvRow(leg, executor.realSteps(), static_cast<long>(o.arrivals.size())) +
                "\n";
        }
    };
    executor.onChange = [&](std::size_t, long steps) { o.changedAt.push_back(steps); };
    if (trace) executor.onTrace = [&](const TraceRecord& t) { o.trace += traceCsvRow(t) + "\n"; };
    executor.runToEnd();
    return o;
}

// --jobs N: runs 1..R on N threads (each run is independent: its own executor and seed); `commit`
// gets each run's output on this thread in run order, so every file and stream gets the bytes
// that --jobs 1 writes.
void runInParallel(const Maze& maze, const ExperimentConfig& config, int threads, bool csv,
                   bool trace, const std::function<void(RunOutput&)>& commit) {
    std::vector<std::optional<RunOutput>> finished(config.runs);
    std::mutex mutex;
    std::condition_variable ready;
    int next = 0;
    bool stop = false;
    std::exception_ptr failure;
    const auto work = [&] {
        for (;;) {
            int run = 0;
            {
                const std::lock_guard lock(mutex);
                if (stop || next == config.runs) return;
                run = next++;
            }
            try {
                RunOutput o = runBuffered(maze, config, run + 1, csv, trace);
                const std::lock_guard lock(mutex);
                finished[run] = std::move(o);
            } catch (...) {
                const std::lock_guard lock(mutex);
                if (!failure) failure = std::current_exception();
                stop = true;
            }
            ready.notify_all();
        }
    };
    std::vector<std::thread> pool;
    for (int i = 0; i < std::min(threads, config.runs); ++i)
        pool.emplace_back(work);
    try {
        for (int run = 0; run < config.runs; ++run) {
            std::unique_lock lock(mutex);
            ready.wait(lock, [&] { return finished[run].has_value() || failure; });
            if (!finished[run]) break;
            RunOutput o = std::move(*finished[run]);
            finished[run].reset();
            lock.unlock();
            commit(o);
        }
    } catch (...) {
        const std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
    }
    for (std::thread& t : pool)
        t.join();
    if (failure) std::rethrow_exception(failure);
}

std::string formatFixed(double v, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

} // namespace

int runExperimentCommand(const QStringList& args) {
    QCommandLineParser p;
    p.setApplicationDescription("Runs Dyna-PI experiments in the grid world.");
    p.addHelpOption();
    const ExperimentConfig d;
    p.addOptions({
        {"maze", "The .maze file.", "FILE"},
        {"mode", "dyna, symmetric or cooperative (default cooperative).", "MODE", modeName(d.mode)},
        {"robots", "Number of robots (cooperative mode; default 2).", "N", "2"},
        {"trials", "Trials per robot (default 5).", "T", "5"},
        {"planning-steps", "Hypothetical steps K per real step (default 100).", "K", "100"},
        {"runs", "Independent runs (default 1).", "R", "1"},
        {"seed", "Seed of run 1; run i uses a seed derived from it (default 1).", "S", "1"},
        {"loss", "Probability that a message is lost (default 0).", "P", "0"},
        {"noise", "Std. deviation of the noise on shared policy values (default 0).", "SIGMA", "0"},
        {"max-steps", "Steps after which a leg ends the robot's run (default 100000).", "M",
         "100000"},
        {"jobs",
         "Runs at the same time, one a thread (default 1); the output is the same whatever N.", "N",
         "1"},
        {"csv", "Write one row per leg to FILE.", "FILE"},
        {"trace", "Write one row per robot per tick to FILE.", "FILE"},
        {"checkpoint",
         "Write the run's state to FILE (atomically) after every tick in which a leg ended, for "
         "--resume.",
         "FILE"},
        {"resume",
         "Continue the experiment saved in FILE (give the same other options); keeps writing FILE "
         "and "
         "appends to --csv after the rows the checkpoint counts.",
         "FILE"},
        {"change",
         "At STEP real steps of the team, FILE.maze replaces the world (repeatable; at the first "
         "decision from then on at which no robot stands on a cell it makes an obstacle). The "
         "robots are not told: they find the change by sensing it.",
         "STEP:FILE"},
        {"step-budget",
         "End each run once the team has made N real steps (the book's experiments; default 0: "
         "no budget, --trials then ends the run). Without --trials, the trials are unlimited.",
         "N", "0"},
        {"reward-csv",
         "Write one row per reward (a forward leg that reached the goal) to FILE: run, the team's "
         "real steps, robot, trial and the team's cumulative reward.",
         "FILE"},
        {"kill-at-tick",
         "Test hook (docs/reliability.md): after tick TICK of run RUN, write the checkpoint and "
         "end "
         "the process with SIGKILL, as a kill -9 right then would; needs --checkpoint or --resume.",
         "RUN:TICK"},
    });
    p.addOptions(learnerOptions());
    parseOrThrow(p, args);
    if (p.isSet("help")) {
        printHelp(p, "experiment");
        return kExitOk;
    }
    if (!p.isSet("maze")) throw BadInput("--maze FILE is required");

    ExperimentConfig config;
    const auto mode = modeFromName(p.value("mode").toStdString());
    if (!mode)
        throw BadInput("--mode: '" + p.value("mode").toStdString() +
                       "' is not dyna, symmetric or cooperative");
    config.mode = *mode;
    config.robots = static_cast<int>(integerOption(p, "robots", 1, kMaxRobots));
    if (config.mode != ExperimentMode::Cooperative && !p.isSet("robots")) config.robots = 1;
    config.trials = static_cast<int>(integerOption(p, "trials", 1, 1000000));
    applyLearnerOptions(p, config);
    if (config.planning == PlanningMode::Auto)
        throw BadInput("--planning auto: only on the rig (coopdyna-cli run --rig sim|hardware): "
                       "the grid executor's steps take no time, so there is no drive time to "
                       "plan in; use --planning-steps K");
    config.params.planningSteps = static_cast<int>(integerOption(p, "planning-steps", 0, 1000000));
    config.runs = static_cast<int>(integerOption(p, "runs", 1, 1000000));
    config.seed = unsignedOption(p, "seed");
    config.loss = doubleOption(p, "loss");
    config.noise = doubleOption(p, "noise");
    config.maxSteps = static_cast<int>(integerOption(p, "max-steps", 1, 1000000000));
    config.stepBudget = integerOption(p, "step-budget", 0, 1L << 50);
    if (config.stepBudget > 0 && !p.isSet("trials")) config.trials = 1000000;
    std::vector<std::string> changeTexts;
    for (const QString& c : p.values("change"))
        changeTexts.push_back(c.toStdString());
    config.changes = parseWorldChanges(changeTexts, "--change");
    const int jobs = static_cast<int>(integerOption(p, "jobs", 1, 256));
    if (jobs > 1 && (p.isSet("checkpoint") || p.isSet("resume")))
        throw BadInput("--checkpoint and --resume save one run at a time: leave out --jobs");
    // The summary of a resumed run counts the legs before the checkpoint from the CSV's rows.
    if ((p.isSet("checkpoint") || p.isSet("resume")) && !p.isSet("csv"))
        throw BadInput("--checkpoint and --resume need --csv FILE: a resumed run's summary counts "
                       "the legs before the checkpoint from its rows");
    if (auto problem = validate(config)) throw BadInput(*problem);
    // --kill-at-tick RUN:TICK (tests of the resume): the run and the tick after which to die.
    std::optional<std::pair<int, long>> killAt;
    if (p.isSet("kill-at-tick")) {
        const QStringList parts = p.value("kill-at-tick").split(':');
        bool runOk = false, tickOk = false;
        const int run = parts.size() == 2 ? parts[0].toInt(&runOk) : 0;
        const long tick = parts.size() == 2 ? parts[1].toLong(&tickOk) : 0;
        if (!runOk || !tickOk || run < 1 || tick < 1)
            throw BadInput("--kill-at-tick: '" + p.value("kill-at-tick").toStdString() +
                           "' is not RUN:TICK (whole numbers, both at least 1)");
        if (!p.isSet("checkpoint") && !p.isSet("resume"))
            throw BadInput("--kill-at-tick writes the checkpoint it dies after: give --checkpoint "
                           "FILE or --resume FILE");
        killAt = std::pair{run, tick};
    }

    const MazeLoad load = loadMazeFile(p.value("maze"));
    if (!load.maze) throw BadInput(load.error);
    const Maze& maze = *load.maze;
    const std::vector<Cell> homes = robotHomes(maze, config.robots);
    if (static_cast<int>(homes.size()) != config.robots)
        throw BadInput(p.value("maze").toStdString() + ": no room for " +
                       std::to_string(config.robots) + " robots");

    // The options that decide the run's output, for checking that a resume continues the same run.
    const std::string options =
        decidingOptions(p, {"checkpoint", "resume", "jobs", "kill-at-tick"});
    const QString checkpointPath = checkpointFile(p);
    if (p.isSet("resume") && p.isSet("trace"))
        throw BadInput("--trace cannot be resumed; leave it out with --resume");
    const std::optional<ExperimentCheckpoint> resumeFrom = resumedCheckpoint(p, options);
    std::vector<LegRecord> keptLegs;
    if (resumeFrom) {
        if (resumeFrom->run > config.runs)
            throw BadInput(checkpointPath.toStdString() + ":3:5: run out of range");
        if (p.isSet("csv")) keptLegs = keepCsvRows(p.value("csv"), resumeFrom->csvRows);
    }

    std::unique_ptr<CsvWriter> csv;
    if (p.isSet("csv"))
        csv = std::make_unique<CsvWriter>(p.value("csv"), kLegsCsvHeader, true,
                                          resumeFrom.has_value());
    long csvRows = resumeFrom ? resumeFrom->csvRows : 0;
    std::unique_ptr<CsvWriter> trace;
    if (p.isSet("trace"))
        trace = std::make_unique<CsvWriter>(
            p.value("trace"), "run,tick,robot,row,col,action,next_row,next_col,kind", false);

    TrialStatistics stats;
    for (const LegRecord& leg : keptLegs)
        stats.add(leg);
    ProgressBar progress("experiment");
    // Capped legs among the rows the checkpoint counts: the CSV does not tell them apart.
    long cappedLegs = resumeFrom ? resumeFrom->cappedLegs : 0;
    std::string engineRules; // the rules as the first run's engine holds them
    try {
        const GridExecutor probe(maze, config, 1);
        ExperimentConfig held = probe.config();
        held.params = probe.robots().front().agent.parameters();
        engineRules = describeRules(held);
    } catch (const std::invalid_argument& e) {
        throw BadInput(std::string("--change ") + e.what()); // a change that can never apply
    }
    if (p.isSet("resume") && p.isSet("reward-csv"))
        throw BadInput("--reward-csv cannot be resumed; leave it out with --resume");
    std::unique_ptr<CsvWriter> reward;
    if (p.isSet("reward-csv"))
        reward = std::make_unique<CsvWriter>(p.value("reward-csv"), kRewardCsvHeader, false);
    std::vector<std::vector<long>> changedAt(config.changes.size());
    std::vector<std::vector<long>> arrivals; // per run, for the cumulative reward summary
    int firstRun = resumeFrom ? resumeFrom->run : 1;
    if (jobs > 1) {
        int committed = 0;
        runInParallel(maze, config, jobs, csv != nullptr, trace != nullptr, [&](RunOutput& o) {
            for (const LegRecord& leg : o.legs) {
                stats.add(leg);
                if (leg.capped) ++cappedLegs;
            }
            if (csv) csv->rows(o.csv);
            if (trace) trace->rows(o.trace);
            if (reward) reward->rows(o.reward);
            for (std::size_t i = 0; i < o.changedAt.size(); ++i)
                changedAt[i].push_back(o.changedAt[i]);
            arrivals.push_back(o.arrivals);
            std::fputs(o.notes.c_str(), stderr);
            progress.update(static_cast<double>(++committed) / config.runs);
        });
        firstRun = config.runs + 1; // done
    }
    for (int run = firstRun; run <= config.runs; ++run) {
        GridExecutor executor(maze, config, run);
        if (resumeFrom && run == resumeFrom->run) {
            try {
                restoreCheckpoint(executor, resumeFrom->executor,
                                  checkpointPath.toStdString() + " (from line " +
                                      std::to_string(kExperimentCheckpointEngineLine) + ")");
            } catch (const CheckpointError& e) {
                throw BadInput(e.what());
            }
        }
        bool legEnded = false;
        const auto checkpoint = [&] {
            if (!checkpointPath.isEmpty())
                saveExperimentCheckpoint(
                    checkpointPath, {options, run, csvRows, writeCheckpoint(executor), cappedLegs});
        };
        executor.onLegEnded = [&](const LegRecord& leg) {
            stats.add(leg);
            legEnded = true;
            if (rewarded(leg)) {
                arrivals.back().push_back(executor.realSteps());
                if (reward)
                    reward->row(rewardCsvRow(leg, executor.realSteps(),
                                             static_cast<long>(arrivals.back().size())));
            }
            if (csv) ++csvRows;
            if (csv) csv->row(legsCsvRow(leg));
            if (leg.capped) {
                ++cappedLegs;
                std::fputs(cappedLegNote(leg, config.maxSteps).c_str(), stderr);
            }
            double done = 0;
            for (const RobotRun& r : executor.robots())
                done += std::min(1.0, (r.trial - 1.0) / config.trials);
            progress.update((run - 1 + done / config.robots) / config.runs);
        };
        if (trace) executor.onTrace = [&](const TraceRecord& t) { trace->row(traceCsvRow(t)); };
        arrivals.emplace_back();
        executor.onChange = [&](std::size_t i, long steps) { changedAt[i].push_back(steps); };
        checkpoint();
        while (!executor.finished()) {
            legEnded = false;
            executor.tick();
            const bool kill = killAt && *killAt == std::pair{run, executor.ticks()};
            // Whole ticks only: a leg's callback comes mid-tick.
            if (legEnded || kill) checkpoint();
            if (kill) std::raise(SIGKILL); // no clean-up: files are as a kill -9 leaves them
        }
    }
    progress.update(1.0);

    std::printf(
        "maze %s (%dx%d), mode %s, planner %s, %d robot%s, %d trials, %d run%s, seed %llu\n",
        qPrintable(p.value("maze")), maze.rows(), maze.cols(), modeName(config.mode),
        config.params.planner.c_str(), config.robots, config.robots == 1 ? "" : "s", config.trials,
        config.runs, config.runs == 1 ? "" : "s", static_cast<unsigned long long>(config.seed));
    std::printf("rules: %s\n", engineRules.c_str());
    if (cappedLegs > 0)
        std::printf("capped legs: %ld (reached --max-steps %d; counted with %d steps)\n",
                    cappedLegs, config.maxSteps, config.maxSteps);
    // A resumed run summarises neither (the steps before the checkpoint are not in its CSV).
    for (std::size_t i = 0; i < config.changes.size() && !resumeFrom; ++i) {
        const std::vector<long>& at = changedAt[i];
        std::printf("change %zu (%s, step %ld): ", i + 1, config.changes[i].source.c_str(),
                    config.changes[i].step);
        if (at.empty()) {
            std::printf("never applied\n");
        } else {
            double mean = 0;
            for (long a : at)
                mean += static_cast<double>(a) / static_cast<double>(at.size());
            std::printf("applied in %zu of %d run%s, at step %s on average (%ld..%ld)\n", at.size(),
                        config.runs, config.runs == 1 ? "" : "s", formatFixed(mean, 1).c_str(),
                        *std::min_element(at.begin(), at.end()),
                        *std::max_element(at.begin(), at.end()));
        }
    }
    if (config.stepBudget > 0 && !resumeFrom) {
        // The book's measure: cumulative reward at a third, two thirds and the end of the budget.
        std::printf("cumulative reward (mean over %d runs) at step", config.runs);
        for (long k : {1L, 2L, 3L}) {
            const long step = config.stepBudget * k / 3;
            double sum = 0;
            for (const std::vector<long>& run : arrivals)
                sum += static_cast<double>(std::upper_bound(run.begin(), run.end(), step) -
                                           run.begin());
            std::printf(" %ld: %s", step, formatFixed(sum / config.runs, 2).c_str());
        }
        std::printf("\n");
    }
    std::printf("shortest path:");
    for (int r = 0; r < config.robots; ++r)
        std::printf(" robot %d %d", r + 1,
                    shortestPathLength(maze, homes[r], maze.goal()).value_or(-1));
    std::printf("\nmean steps per trial%s and deadlocks per trial, over runs\n",
                config.symmetric() ? " (mean of the forward and back legs)" : "");
    std::string header = "trial";
    for (int r = 1; r <= config.robots; ++r)
        header +=
            "\trobot" + std::to_string(r) + "_steps\trobot" + std::to_string(r) + "_deadlocks";
    std::printf("%s\n", header.c_str());
    int lastTrial = config.trials;
    if (config.stepBudget > 0) { // the budget ends the runs: only the trials that happened
        lastTrial = 0;
        for (int t = 1; t <= config.trials; ++t)
            for (int r = 1; r <= config.robots; ++r)
                if (stats.summary(r, t).runs > 0) lastTrial = t;
    }
    for (int t = 1; t <= lastTrial; ++t) {
        std::string line = std::to_string(t);
        for (int r = 1; r <= config.robots; ++r) {
            const TrialSummary s = stats.summary(r, t);
            line +=
                s.runs ? "\t" + formatFixed(s.meanSteps, 1) + "\t" + formatFixed(s.meanDeadlocks, 1)
                       : "\t-\t-";
        }
        std::printf("%s\n", line.c_str());
    }
    return kExitOk;
}

} // namespace coopdyna::cli
