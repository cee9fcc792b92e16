// Runs one run of an experiment in the grid world: robots move cell to cell in synchronous ticks.
#pragma once

#include "experiment/ExperimentConfig.h"
#include "grid/Maze.h"
#include "learning/DynaAgent.h"
#include "random/Random.h"
#include "team/DeadlockResolver.h"
#include "team/TeamChannel.h"

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace coopdyna {

struct LegRecord {
    int run = 1;   // 1-based
    int robot = 1; // 1-based
    int trial = 1; // 1-based
    Leg leg = Leg::Forward;
    int steps = 0;
    int deadlocks = 0;   // the paper's deadlock events the robot was part of (findPaperDeadlocks)
    int forced = 0;      // steps not from its policy because of a deadlock rule (TeamMove::forced)
    bool capped = false; // the leg reached --max-steps and ended the robot's run
};

struct TraceRecord {
    int run = 1;
    long tick = 0;
    int robot = 1;
    Cell from;
    std::optional<Action> action; // nullopt: the robot waited
    Cell to;
    bool deadlock = false; // the move came from a deadlock rule, not from the policy
};

class GridExecutor;

// What a recording hears from a team as it runs (the replay's input, docs/recording.md): each
// decision, each real step's learning with what the team received, and the planning whose amount
// depends on time (the rig's `--planning auto`). Called on the executor's thread, inside tick(),
// decide(), apply() and plan(); an observer only copies what it is told.
class DecisionObserver {
public:
    struct Delivery {
        int receiver = 0; // 0-based
        TeamPayload payload;
    };
    virtual ~DecisionObserver() = default;
    // decide() has drawn decision executor.ticks(); `moves` are every robot's (a finished robot's
    // is none), the robots still where they were.
    virtual void decided(const GridExecutor& executor, const std::vector<TeamMove>& moves) = 0;
    // apply() has learned robot r's real step `move`: its report, and what the channel delivered
    // to the others meanwhile (in order of sending).
    virtual void learned(const GridExecutor& executor, int r, const TeamMove& move,
                         const RealStepReport& report, const std::vector<Delivery>& delivered) = 0;
    // plan() made `steps` hypothetical steps for robot r with its own stream (minSteps, maxSteps
    // as asked).
    virtual void planned(const GridExecutor& executor, int r, long minSteps, long maxSteps,
                         long steps) {
        (void)executor, (void)r, (void)minSteps, (void)maxSteps, (void)steps;
    }
    // The rig's planning shadows (`--planning auto`, rig/RigTrialSupervisor.h), one entry per
    // robot: an interval began on copies of the robots with budget[r] > 0; it ended swapped in
    // (planned[r] steps each) or discarded; a discarded interval's steps, once the thread parked.
    // changeMaze() replaced the world (an operator's edit; a scripted change is the config's and
    // not reported): executor.maze() is the new one.
    virtual void mazeChanged(const GridExecutor& executor) { (void)executor; }
    virtual void shadowsStarted(const std::vector<long>& budget) { (void)budget; }
    virtual void shadowsSwapped(const std::vector<long>& planned) { (void)planned; }
    virtual void shadowsDiscarded() {}
    virtual void discardedPlanned(const std::vector<long>& planned) { (void)planned; }
};

struct RobotRun {
    DynaAgent agent;
    Random rng;
    int trial = 1;
    int legSteps = 0;
    int legDeadlocks = 0;
    int legForced = 0;
    bool finished = false;
};

class GridExecutor {
public:
    GridExecutor(const Maze& maze, const ExperimentConfig& config, int run);

    bool finished() const;
    // One synchronous tick: every robot that has not finished makes one real decision. Throws
    // std::logic_error under PlanningMode::Auto (there is no drive time to fill).
    void tick();
    // The two halves of a tick, for a caller whose real steps take time (the rig supervisor).
    // decide(): every robot that has not finished draws its action from eq. (1) and the team's
    // deadlock rule settles clashes in `scene` (the maze, or the maze with parked robots as
    // obstacles); finished robots get no move. Counts a tick.
    std::vector<TeamMove> decide(const Maze& scene);
    // The end of robot r's real step `move`: learning (a forced move learns nothing), sharing
    // with the team, and the leg's book-keeping. With PlanningMode::Auto the step plans nothing:
    // the caller plans between decisions (plan()).
    void apply(int r, const TeamMove& move);
    // Robot r's hypothetical steps between decisions (PlanningMode::Auto: the rig's planning
    // thread): DynaAgent::planUntil with the robot's own random stream. The caller makes sure
    // nothing else touches the team meanwhile.
    long plan(int r, const std::atomic<bool>& stop, long minSteps, long maxSteps);
    // Exchanges robot r's learner with `other`, an agent of the same grid and parameters (the
    // rig's planning shadow: a copy of this robot's learner that was planned on while nothing
    // else changed it). Swaps, copies nothing; the robot's random stream stays.
    void exchangeAgent(int r, DynaAgent& other);
    // The robots stand elsewhere than their agents believe and the operator accepts where they
    // are (rig robots carried off, issue 27): each agent goes on from its cell in `cells` (one
    // per robot), which its map marks free. Throws std::invalid_argument (nothing changes) if a
    // cell is outside the maze, an obstacle, or two robots share one.
    void relocate(const std::vector<Cell>& cells);
    void runToEnd();
    long ticks() const { return ticks_; }
    // Real steps the team has made (every robot's apply() counted once): the clock of scripted
    // changes and of the step budget (ExperimentConfig::changes, stepBudget).
    long realSteps() const { return realSteps_; }
    // For a replay (replay/RunReplay.h) that restores a checkpoint written while the world was
    // unchanged: such a checkpoint has no 'world' line, so it does not carry the count.
    void setRealSteps(long steps) { realSteps_ = steps; }

    // Why `next` cannot replace the world now, or nullopt when it can: another size, the goal on
    // an obstacle or on a robot's home, a robot's home made an obstacle, a robot that has not
    // finished standing on a cell `next` makes an obstacle, or the cell that was the goal made an
    // obstacle while the goal moves (the robots keep it free until they find the goal gone).
    // Cells are named as (row, column), robots from 1.
    std::optional<std::string> changeProblem(const Maze& next) const;
    // Replaces the world's obstacles and goal with `next`'s from the next decision on (its name,
    // cell side and marked homes stay; the robots keep their homes). The robots are not told:
    // they find the change by sensing (DynaAgent::realStep) and share it as any other discovery.
    // Throws std::invalid_argument with changeProblem()'s text, and changes nothing then.
    void changeMaze(const Maze& next);
    // Scripted changes applied so far (ExperimentConfig::changes; a due one waits while a robot
    // stands where it puts an obstacle).
    std::size_t changesApplied() const { return changesApplied_; }
    // Whether the world is no longer the maze the executor was made with (changeMaze).
    bool mazeChanged() const { return mazeChanged_; }

    const Maze& maze() const { return maze_; }
    const ExperimentConfig& config() const { return config_; }
    const std::vector<RobotRun>& robots() const { return robots_; }
    const DeadlockResolver& deadlockResolver() const { return *resolver_; }

    std::function<void(const LegRecord&)> onLegEnded;
    std::function<void(const TraceRecord&)> onTrace;
    // The recording's hook (nullptr: none); not owned, outlives the calls.
    void setObserver(DecisionObserver* observer) { observer_ = observer; }
    DecisionObserver* observer() const { return observer_; }
    // A scripted change (0-based index in ExperimentConfig::changes) took effect at `realSteps`.
    std::function<void(std::size_t change, long realSteps)> onChange;

private:
    friend void restoreCheckpoint(GridExecutor&, std::string_view, const std::string&);
    friend std::string writeCheckpoint(const GridExecutor&);
    void endLeg(int r, Leg leg, bool capped);
    // What makes `next` unfit whatever the robots do (its size, goal and homes).
    std::optional<std::string> fixedProblem(const Maze& next) const;
    void applyDueChanges();

    Maze maze_;
    ExperimentConfig config_;
    int run_;
    std::vector<RobotRun> robots_;
    std::unique_ptr<TeamChannel> channel_;
    std::unique_ptr<DeadlockResolver> resolver_;
    long ticks_ = 0;
    DecisionObserver* observer_ = nullptr;
    std::vector<DecisionObserver::Delivery> delivered_; // reused by apply() for the observer
    long realSteps_ = 0;
    std::size_t changesApplied_ = 0;
    bool mazeChanged_ = false;
    bool applyingScripted_ = false; // changeMaze() called by applyDueChanges()
};

} // namespace coopdyna
