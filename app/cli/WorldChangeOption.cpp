#include "cli/WorldChangeOption.h"

#include "cli/CliSupport.h"
#include "files/MazeFile.h"

#include <algorithm>
#include <charconv>

namespace coopdyna::cli {

WorldChange parseWorldChange(const std::string& text, const std::string& what) {
    const std::size_t colon = text.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
        throw BadInput(what + ": '" + text + "' is not STEP:FILE.maze");
    const std::string step = text.substr(0, colon);
    WorldChange change;
    const auto [end, ec] = std::from_chars(step.data(), step.data() + step.size(), change.step);
    if (ec != std::errc() || end != step.data() + step.size() || change.step < 0)
        throw BadInput(what + ": '" + step + "' in '" + text +
                       "' is not a step (a whole number of the team's real steps, at least 0)");
    change.source = text.substr(colon + 1);
    const MazeLoad load = loadMazeFile(QString::fromStdString(change.source));
    if (!load.maze) throw BadInput(what + ": " + load.error);
    change.maze = *load.maze;
    return change;
}

std::vector<WorldChange> parseWorldChanges(const std::vector<std::string>& texts,
                                           const std::string& what) {
    std::vector<WorldChange> out;
    for (const std::string& t : texts)
        out.push_back(parseWorldChange(t, what));
    std::stable_sort(out.begin(), out.end(),
                     [](const WorldChange& a, const WorldChange& b) { return a.step < b.step; });
    return out;
}

} // namespace coopdyna::cli
