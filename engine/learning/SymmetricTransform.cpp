#include "learning/SymmetricTransform.h"

namespace coopdyna {

std::optional<PolicyEntry> transformPartner(const WorldModel& model, PolicyEntry entry) {
    const Cell n = neighbour(entry.cell, entry.action);
    if (model.blocks(n)) return std::nullopt;
    return PolicyEntry{n, opposite(entry.action)};
}

void transformPolicy(PolicyTable& policy, const WorldModel& model) {
    const GridShape shape = policy.shape();
    const PolicyTable old = policy; // the paper's auxiliary table policy(i, j)
    for (int i = 0; i < shape.cellCount(); ++i) {
        if (model.knownObstacle(i)) continue;
        const Cell x = shape.cellAt(i);
        for (Action a : kAllActions)
            if (auto partner = transformPartner(model, {x, a}))
                policy.set(i, a, old.value(partner->cell, partner->action));
    }
}

} // namespace coopdyna
