#include "team/TeamChannel.h"

namespace coopdyna {

LossyTeamChannel::LossyTeamChannel(int robots, double loss, double noise, std::uint64_t seed)
    : loss_(loss), noise_(noise), rng_(seed), inboxes_(robots) {}

void LossyTeamChannel::broadcast(const TeamMessage& message) {
    for (int r = 0; r < static_cast<int>(inboxes_.size()); ++r) {
        if (r == message.sender) continue;
        // Draw for every delivery even when loss is 0 or 1, so that the sequence of draws (and with
        // it the noise) does not depend on the loss setting.
        const bool dropped = rng_.uniform() < loss_;
        TeamPayload payload = message.payload;
        if (auto* value = std::get_if<SharedPolicyValue>(&payload)) {
            const double n = rng_.normal();
            value->value += static_cast<float>(noise_ * n);
        }
        if (dropped) {
            ++lost_;
            continue;
        }
        ++delivered_;
        inboxes_[r].push_back(std::move(payload));
    }
}

std::vector<TeamPayload> LossyTeamChannel::take(int receiver) {
    std::vector<TeamPayload> out;
    out.swap(inboxes_[receiver]);
    return out;
}

void receive(DynaAgent& agent, const TeamPayload& payload) {
    if (const auto* o = std::get_if<ObstacleMessage>(&payload))
        agent.receiveObstacle(o->cell);
    else if (const auto* g = std::get_if<GoalMessage>(&payload))
        agent.receiveGoal(g->cell);
    else if (const auto* f = std::get_if<FreeMessage>(&payload))
        agent.receiveFree(f->cell);
    else if (const auto* gone = std::get_if<GoalGoneMessage>(&payload))
        agent.receiveGoalGone(gone->cell);
    else
        agent.receivePolicyValue(std::get<SharedPolicyValue>(payload));
}

} // namespace coopdyna
