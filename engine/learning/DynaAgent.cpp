#include "learning/DynaAgent.h"

#include "names/NameTable.h"
#include "planners/Planner.h"
#include "planners/PlannerRegistry.h"

#include <algorithm>
#include <stdexcept>

namespace coopdyna {

namespace {

constexpr NameTable<SharingRule, 2>
    kSharingRules({{{SharingRule::Oriented, "oriented"}, {SharingRule::Paper, "paper"}}});

} // namespace

const char* sharingRuleName(SharingRule rule) {
    return kSharingRules.name(rule);
}

std::optional<SharingRule> sharingRuleFromName(const std::string& name) {
    return kSharingRules.value(name);
}

PlannerSlot::PlannerSlot(std::unique_ptr<Planner> planner) : planner_(std::move(planner)) {}
PlannerSlot::PlannerSlot(const PlannerSlot& other)
    : planner_(other.planner_ ? other.planner_->clone() : nullptr) {}
PlannerSlot& PlannerSlot::operator=(const PlannerSlot& other) {
    if (this == &other) return *this;
    if (planner_ && other.planner_ && planner_->name() == other.planner_->name())
        planner_->assign(*other.planner_);
    else
        planner_ = other.planner_ ? other.planner_->clone() : nullptr;
    return *this;
}
PlannerSlot::PlannerSlot(PlannerSlot&& other) noexcept = default;
PlannerSlot& PlannerSlot::operator=(PlannerSlot&& other) noexcept = default;
PlannerSlot::~PlannerSlot() = default;

namespace {

std::unique_ptr<Planner> makePlanner(const DynaParameters& params) {
    const PlannerInfo* info = findPlanner(params.planner);
    if (!info) throw std::invalid_argument("no planner is named '" + params.planner + "'");
    return info->make(params);
}

} // namespace

std::shared_ptr<const DynaAgent::NeighbourTable> DynaAgent::neighbourTable(GridShape shape) {
    auto table = std::make_shared<NeighbourTable>(shape.cellCount());
    for (int i = 0; i < shape.cellCount(); ++i)
        for (Action a : kAllActions) {
            const Cell n = neighbour(shape.cellAt(i), a);
            (*table)[i][coopdyna::index(a)] = shape.contains(n) ? shape.indexOf(n) : -1;
        }
    return table;
}

DynaAgent::DynaAgent(GridShape shape, Cell home, DynaParameters params, bool symmetric,
                     std::shared_ptr<const NeighbourTable> neighbours)
    : shape_(shape), params_(params), symmetric_(symmetric),
      neighbours_(neighbours && static_cast<int>(neighbours->size()) == shape.cellCount()
                      ? std::move(neighbours)
                      : neighbourTable(shape)),
      model_(shape, home), policy_(shape), values_{std::vector<float>(shape.cellCount(), 0.0f),
                                                   std::vector<float>(shape.cellCount(), 0.0f)},
      position_(home), planner_(makePlanner(params_)), decisionLeg_(shape.cellCount(), 0),
      decisionCount_(shape.cellCount(), 0) {
    planner_->start(*this);
}

Action DynaAgent::chooseAction(Random& rng) const {
    return planner_->choose(*this, rng);
}

int DynaAgent::decisionsHere(Cell c) const {
    const int i = index(c);
    return decisionLeg_[i] == legSerial_ ? decisionCount_[i] : 0;
}

std::vector<std::pair<int, int>> DynaAgent::decisionCounts() const {
    std::vector<std::pair<int, int>> out;
    for (int i = 0; i < shape_.cellCount(); ++i)
        if (decisionLeg_[i] == legSerial_ && decisionCount_[i] > 0)
            out.emplace_back(i, decisionCount_[i]);
    return out;
}

void DynaAgent::setDecisionCounts(const std::vector<std::pair<int, int>>& counts) {
    ++legSerial_; // forgets every count of the leg before
    for (const auto& [cell, count] : counts) {
        if (cell < 0 || cell >= shape_.cellCount()) continue;
        decisionLeg_[cell] = legSerial_;
        decisionCount_[cell] = static_cast<std::uint16_t>(std::clamp(count, 0, 65535));
    }
}

float DynaAgent::decisionTemperature() const {
    if (params_.revisitScale <= 0) return 1.0f;
    return std::max(1.0f, static_cast<float>(decisionsHere(position_) / params_.revisitScale));
}

std::optional<Cell> DynaAgent::target() const {
    if (leg_ == Leg::Back) return model_.home();
    return model_.goal();
}

int DynaAgent::targetIndex() const {
    const auto t = target();
    return t ? index(*t) : -1;
}

void DynaAgent::plan(Random& rng, int steps) {
    if (steps > 0) plannedSteps_ += steps;
    planner_->plan(*this, rng, steps);
}

long DynaAgent::planUntil(Random& rng, const std::atomic<bool>& stop, long minSteps,
                          long maxSteps) {
    maxSteps = std::max(0L, maxSteps);
    long done = std::clamp(minSteps, 0L, maxSteps);
    if (done > 0) plan(rng, static_cast<int>(std::min<long>(done, 1000000000L)));
    while (done < maxSteps && !stop.load(std::memory_order_acquire)) {
        if (planner_->exhausted()) break;
        const long n = std::min(kStopCheckSteps, maxSteps - done);
        plan(rng, static_cast<int>(n));
        done += n;
    }
    return done;
}

const std::vector<int>& DynaAgent::planningStates(int target) {
    if (!params_.freeSpace || target < 0) return model_.knownFree();
    // An unknown cell is planned like a free one: a hypothetical step into it is not blocked (as
    // always), and now its own value is learned too, so a route through cells nobody has seen is
    // worth what it would be worth if they were open. Rebuilt when the map changes (at most once
    // per real step), in cell order.
    if (openCellsRevision_ != model_.revision()) {
        openCells_.clear();
        for (int i = 0; i < shape_.cellCount(); ++i)
            if (!model_.knownObstacle(i)) openCells_.push_back(i);
        openCellsRevision_ = model_.revision();
    }
    return openCells_;
}

RealStepReport DynaAgent::realStep(Action action, StepOutcome outcome, bool enteredGoal, bool learn,
                                   Random& rng, int planningSteps) {
    RealStepReport report;
    report.leg = leg_;
    const int x = index(position_);
    if (decisionLeg_[x] != legSerial_) {
        decisionLeg_[x] = legSerial_;
        decisionCount_[x] = 0;
    }
    if (decisionCount_[x] < 65535) ++decisionCount_[x];
    const Cell ahead = neighbour(position_, action);
    int y = x;
    if (outcome == StepOutcome::BlockedByObstacle) {
        if (model_.markBlocked(ahead)) {
            report.discoveredObstacle = ahead;
            planner_->obstacleSensed(*this, ahead);
        }
    } else if (outcome == StepOutcome::Moved) {
        // A known obstacle the robot could enter has gone (the world changed): free from now on.
        const bool wasObstacle = model_.knowledge(ahead) == CellKnowledge::Obstacle;
        model_.markFree(ahead);
        if (wasObstacle) {
            report.discoveredFree = ahead;
            planner_->obstacleCleared(*this, ahead);
        }
        if (!enteredGoal && model_.goal() == ahead && model_.forgetGoal()) {
            report.goalGone = ahead; // the goal was moved away from here
            planner_->goalLost(*this);
        }
        if (enteredGoal && model_.markGoal(ahead)) {
            report.discoveredGoal = ahead;
            planner_->goalSensed(*this);
        }
        position_ = ahead;
        y = index(ahead);
    }
    const int target = targetIndex();
    if (learn && outcome != StepOutcome::Stayed) {
        const float delta = planner_->learn(*this, x, action, y, target);
        planner_->learnedRealStep(*this, x, delta, target);
        report.shared = SharedPolicyValue{{shape_.cellAt(x), action}, policy_.value(x, action)};
        // Only goal-directed values mean the same to every robot: a back-leg value travels as the
        // entry the transformation pairs it with (docs/learning-rules.md, "orientation").
        if (leg_ == Leg::Back && params_.sharing == SharingRule::Oriented)
            if (auto partner = transformPartner(model_, report.shared->entry, deadEnds()))
                report.shared->entry = *partner;
    }
    report.legEnded = y == target && target >= 0 && outcome == StepOutcome::Moved;
    plan(rng, planningSteps);
    if (report.legEnded) {
        ++legSerial_;
        if (symmetric_) {
            turnRound();
        } else {
            position_ = model_.home(); // classic Dyna: put back home (simulation only)
        }
    }
    return report;
}

// Section 2.2: transform the policy, move the reward to the other end, switch evaluations.
void DynaAgent::turnRound() {
    transformPolicy(policy_, model_, deadEnds());
    leg_ = leg_ == Leg::Forward ? Leg::Back : Leg::Forward;
    if (leg_ == Leg::Forward) {
        const float limit = static_cast<float>(params_.policyLimit);
        for (const auto& [slot, p] : pending_) {
            const Action a = static_cast<Action>(slot % kActionCount);
            const int x = slot / kActionCount;
            const double w =
                std::ldexp(static_cast<double>(policy_.value(x, a)), -std::min(p.count, 1000));
            policy_.set(x, a, std::clamp(static_cast<float>(w + p.offset), -limit, limit));
        }
        pending_.clear();
    }
    planner_->turnedRound(*this);
}

const std::vector<char>& DynaAgent::deadEnds() {
    if (!params_.keepDeadEnds) {
        deadEnds_.clear(); // the paper's scheme everywhere
        return deadEnds_;
    }
    // The dead ends depend on the known obstacles, the home and the goal only (unknown cells count
    // as open): a newly known free cell does not change them.
    if (deadEndsRevision_ != model_.obstacleRevision()) {
        if (model_.goal())
            deadEnds_ = knownDeadEnds(model_, model_.home(), *model_.goal());
        else
            deadEnds_.clear(); // without the goal nothing is known to be off the way
        deadEndsRevision_ = model_.obstacleRevision();
    }
    return deadEnds_;
}

std::size_t DynaAgent::pendingPolicyValues() const {
    std::size_t n = 0;
    for (const auto& [slot, p] : pending_)
        n += static_cast<std::size_t>(p.count);
    return n;
}

void DynaAgent::average(const SharedPolicyValue& shared) {
    const float limit = static_cast<float>(params_.policyLimit);
    const float w = policy_.value(shared.entry.cell, shared.entry.action);
    policy_.set(shared.entry.cell, shared.entry.action,
                std::clamp((w + shared.value) / 2.0f, -limit, limit));
}

void DynaAgent::receiveObstacle(Cell c) {
    if (c != position_ && model_.markBlocked(c)) planner_->obstacleReceived(*this, c);
}

void DynaAgent::receiveGoal(Cell c) {
    if (model_.markGoal(c)) planner_->goalReceived(*this);
}

void DynaAgent::receiveFree(Cell c) {
    if (!shape_.contains(c)) return;
    const bool wasObstacle = model_.knowledge(c) == CellKnowledge::Obstacle;
    if (model_.markFree(c) && wasObstacle) planner_->obstacleCleared(*this, c);
}

void DynaAgent::receiveGoalGone(Cell c) {
    if (model_.goal() == c && model_.forgetGoal()) planner_->goalLost(*this);
}

void DynaAgent::receivePolicyValue(const SharedPolicyValue& shared) {
    if (!shape_.contains(shared.entry.cell)) return;
    // The sender stood there: the cell is free, and a hypothetical step may start from it. What
    // this robot has sensed itself (a robot parked there on the rig) outweighs the message.
    if (params_.markFreeOnReceipt && model_.knowledge(shared.entry.cell) == CellKnowledge::Unknown)
        model_.markFree(shared.entry.cell);
    if (!symmetric_ || leg_ == Leg::Forward || params_.sharing == SharingRule::Paper) {
        average(shared);
        planner_->policyValueReceived(*this, shape_.indexOf(shared.entry.cell),
                                      shared.entry.action);
    } else {
        PendingAverage& p = pending_[shape_.indexOf(shared.entry.cell) * kActionCount +
                                     coopdyna::index(shared.entry.action)];
        p.offset = p.offset / 2 + shared.value / 2.0;
        ++p.count;
    }
}

} // namespace coopdyna
