#include "grid/GridTypes.h"

namespace coopdyna {

std::optional<Action> actionFromName(std::string_view name) {
    for (Action a : kAllActions)
        if (actionName(a) == name) return a;
    return std::nullopt;
}

std::optional<Action> actionBetween(Cell from, Cell to) {
    for (Action a : kAllActions)
        if (neighbour(from, a) == to) return a;
    return std::nullopt;
}

} // namespace coopdyna
