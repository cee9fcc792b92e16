// The robots' shared channel (paper, section 2.3): what one robot broadcasts and the others
// receive.
#pragma once

#include "grid/GridTypes.h"
#include "learning/DynaAgent.h"
#include "random/Random.h"

#include <string>
#include <variant>
#include <vector>

namespace coopdyna {

struct ObstacleMessage {
    Cell cell;
};
struct GoalMessage {
    Cell cell;
};
// A known obstacle is free now (the world changed; GridExecutor::changeMaze).
struct FreeMessage {
    Cell cell;
};
// The cell held for the goal is not the goal any more.
struct GoalGoneMessage {
    Cell cell;
};
using TeamPayload =
    std::variant<ObstacleMessage, GoalMessage, SharedPolicyValue, FreeMessage, GoalGoneMessage>;

struct TeamMessage {
    int sender = 0; // robot index, 0-based
    TeamPayload payload;
};

// Messages in, messages out: the executor broadcasts, each receiver takes what reaches it. A
// network transport (robots learning on board) implements the same interface.
class TeamChannel {
public:
    virtual ~TeamChannel() = default;
    // Delivers `message` to every robot but the sender, as the channel lets it through.
    virtual void broadcast(const TeamMessage& message) = 0;
    // What has reached robot `receiver` since the last call, in order of sending.
    virtual std::vector<TeamPayload> take(int receiver) = 0;
    // The channel's own state between steps (its random stream), for checkpoints; a channel with
    // none returns "" and accepts "".
    virtual std::string state() const { return {}; }
    virtual bool setState(const std::string& text) { return text.empty(); }
};

// The simulated radio channel: each delivery is lost with probability `loss`, and policy values
// reach each receiver with Gaussian noise of standard deviation `noise`. Seeded.
class LossyTeamChannel final : public TeamChannel {
public:
    LossyTeamChannel(int robots, double loss, double noise, std::uint64_t seed);
    void broadcast(const TeamMessage& message) override;
    std::vector<TeamPayload> take(int receiver) override;
    std::string state() const override { return rng_.state(); }
    bool setState(const std::string& text) override { return rng_.setState(text); }
    long delivered() const { return delivered_; }
    long lost() const { return lost_; }

private:
    double loss_;
    double noise_;
    Random rng_;
    std::vector<std::vector<TeamPayload>> inboxes_;
    long delivered_ = 0;
    long lost_ = 0;
};

// Applies what a robot received to its learner.
void receive(DynaAgent& agent, const TeamPayload& payload);

// Section 2.3 for one real step of robot `sender`: it broadcasts a new obstacle, an obstacle that
// has gone, a goal that has gone, the goal and its new policy value, then every one of the `robots`
// robots takes in what has reached it. `agentOf(i)` gives robot i's learner (the grid executor and
// the rig supervisor keep them differently).
template <typename AgentOf, typename OnReceived>
void shareRealStep(TeamChannel& channel, int sender, const RealStepReport& report, int robots,
                   AgentOf&& agentOf, OnReceived&& onReceived) {
    if (report.discoveredObstacle)
        channel.broadcast({sender, ObstacleMessage{*report.discoveredObstacle}});
    if (report.discoveredFree) channel.broadcast({sender, FreeMessage{*report.discoveredFree}});
    if (report.goalGone) channel.broadcast({sender, GoalGoneMessage{*report.goalGone}});
    if (report.discoveredGoal) channel.broadcast({sender, GoalMessage{*report.discoveredGoal}});
    if (report.shared) channel.broadcast({sender, *report.shared});
    for (int other = 0; other < robots; ++other)
        for (const TeamPayload& p : channel.take(other)) {
            receive(agentOf(other), p);
            onReceived(other, p); // a recording's copy of what reached robot `other`
        }
}
template <typename AgentOf>
void shareRealStep(TeamChannel& channel, int sender, const RealStepReport& report, int robots,
                   AgentOf&& agentOf) {
    shareRealStep(channel, sender, report, robots, agentOf, [](int, const TeamPayload&) {});
}

} // namespace coopdyna
