#include "cli/AblationFigure.h"

#include "cli/CliSupport.h"
#include "cli/CsvHeader.h"
#include "cli/PlotCharts.h"

#include <QFile>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace coopdyna::cli {

namespace {

// Student's t quantile for a two-sided 95 % interval with `df` degrees of freedom.
double t95(int df) {
    static const double table[] = {0,     12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365,
                                   2.306, 2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
                                   2.120, 2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069,
                                   2.064, 2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
    if (df <= 0) return 0;
    if (df <= 30) return table[df];
    return 1.96 + 2.4 / df; // within 0.002 of the quantile above 30
}

Estimate estimate(const std::vector<double>& xs) {
    Estimate e;
    e.runs = static_cast<int>(xs.size());
    if (xs.empty()) return e;
    double sum = 0;
    for (double x : xs)
        sum += x;
    e.mean = sum / e.runs;
    if (e.runs < 2) return e;
    double ss = 0;
    for (double x : xs)
        ss += (x - e.mean) * (x - e.mean);
    e.half = t95(e.runs - 1) * std::sqrt(ss / (e.runs - 1) / e.runs);
    return e;
}

std::string fixed(double v, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

std::string shown(const Estimate& e) {
    if (e.runs == 0) return "–";
    const int d = e.mean >= 100 ? 0 : 1;
    return fixed(e.mean, d) + " ± " + fixed(e.half, d) +
           (e.runs < 30 ? " (n " + std::to_string(e.runs) + ")" : "");
}

} // namespace

std::vector<AblationCell> readAblation(const QStringList& csvFiles) {
    struct Acc {
        std::map<int, std::pair<double, int>> first;  // run -> (sum, robots)
        std::map<int, std::pair<double, int>> trial5; // run -> (sum of robot means, robots)
        std::map<std::pair<int, int>, std::pair<double, int>> t5legs; // (run, robot) -> legs
        std::map<int, double> total, deadlocks; // run -> sum over every leg and robot
        std::map<std::pair<int, int>, std::map<int, std::pair<double, int>>>
            trialLegs; // (run, robot) -> trial -> (steps, legs)
        int capped = 0, legs = 0, maxSteps = 0;
        std::size_t order = 0;
    };
    std::map<std::string, Acc> acc;
    for (const QString& path : csvFiles) {
        QFile file(path);
        const CsvHeader header(file, path, "a sweep CSV of studies/ablation.json?");
        auto col = [&](const char* name) { return header.column(name); };
        const int cVariant = col("variant"), cMax = col("max_steps"), cRun = col("run"),
                  cRobot = col("robot"), cTrial = col("trial"), cLeg = col("leg"),
                  cSteps = col("steps");
        const int cDeadlocks = header.optionalColumn("deadlocks"); // optional
        int line = 1;
        while (!file.atEnd()) {
            ++line;
            const QByteArray text = file.readLine().trimmed();
            if (text.isEmpty()) continue;
            const QList<QByteArray> f = text.split(',');
            if (f.size() != header.size())
                throw BadInput(path.toStdString() + ":" + std::to_string(line) +
                               ": not a row of this CSV");
            bool ok1 = false, ok2 = false, ok3 = false, ok4 = false, ok5 = false, ok6 = false;
            const int run = f[cRun].toInt(&ok1), robot = f[cRobot].toInt(&ok2),
                      trial = f[cTrial].toInt(&ok3), steps = f[cSteps].toInt(&ok4),
                      maxSteps = f[cMax].toInt(&ok5);
            ok6 = cDeadlocks < 0;
            const int deadlocks = ok6 ? 0 : f[cDeadlocks].toInt(&ok6);
            if (!(ok1 && ok2 && ok3 && ok4 && ok5 && ok6))
                throw BadInput(path.toStdString() + ":" + std::to_string(line) +
                               ": not a number where one belongs");
            const std::string variant = f[cVariant].toStdString();
            auto [it, fresh] = acc.try_emplace(variant);
            Acc& a = it->second;
            if (fresh) a.order = acc.size();
            a.maxSteps = maxSteps;
            ++a.legs;
            if (steps >= maxSteps) ++a.capped;
            a.total[run] += steps;
            a.deadlocks[run] += deadlocks;
            auto& t = a.trialLegs[{run, robot}][trial];
            t.first += steps;
            ++t.second;
            const bool forward = f[cLeg] == "forward";
            if (trial == 1 && forward) {
                a.first[run].first += steps;
                ++a.first[run].second;
            }
            if (trial == 5) {
                auto& l = a.t5legs[{run, robot}];
                l.first += steps;
                ++l.second;
            }
        }
    }
    // Keep the config's order (first appearance), which the sweep writes job by job.
    std::vector<std::pair<std::size_t, std::string>> order;
    for (const auto& [variant, a] : acc)
        order.emplace_back(a.order, variant);
    std::sort(order.begin(), order.end());
    std::vector<AblationCell> cells;
    for (const auto& [o, variant] : order) {
        Acc& a = acc[variant];
        AblationCell c;
        const auto cut = variant.find(" / ");
        c.arena = cut == std::string::npos ? variant : variant.substr(0, cut);
        c.variant = cut == std::string::npos ? "" : variant.substr(cut + 3);
        std::vector<double> first, t5;
        for (const auto& [run, s] : a.first)
            first.push_back(s.first / s.second);
        // Trial 5 of a robot: the mean of its two legs, if it had both (a symmetric trial).
        std::map<int, std::pair<double, int>> perRun;
        for (const auto& [key, l] : a.t5legs) {
            perRun[key.first].first += l.first / l.second;
            ++perRun[key.first].second;
        }
        for (const auto& [run, s] : perRun)
            t5.push_back(s.first / s.second);
        std::vector<double> total, deadlocks, last;
        for (const auto& [run, v] : a.total)
            total.push_back(v);
        for (const auto& [run, v] : a.deadlocks)
            deadlocks.push_back(v);
        for (const auto& [key, trials] : a.trialLegs)
            c.lastTrialNumber = std::max(c.lastTrialNumber, trials.rbegin()->first);
        std::map<int, std::pair<double, int>> lastPerRun;
        for (const auto& [key, trials] : a.trialLegs) {
            const auto it = trials.find(c.lastTrialNumber);
            if (it == trials.end()) continue;
            lastPerRun[key.first].first += it->second.first / it->second.second;
            ++lastPerRun[key.first].second;
        }
        for (const auto& [run, s] : lastPerRun)
            last.push_back(s.first / s.second);
        c.total = estimate(total);
        c.deadlocks = estimate(deadlocks);
        c.lastTrial = estimate(last);
        c.firstTrip = estimate(first);
        c.trial5 = estimate(t5);
        c.cappedLegs = a.capped;
        c.legs = a.legs;
        c.maxSteps = a.maxSteps;
        cells.push_back(c);
    }
    return cells;
}

std::string ablationTable(const std::vector<AblationCell>& cells) {
    std::string out;
    std::string arena;
    int number = 0;
    for (const AblationCell& c : cells) {
        if (c.arena != arena) {
            arena = c.arena;
            number = 0;
            out += "\n**" + arena +
                   "**\n\n| # | rules | first trip | trial 5 | capped legs |\n"
                   "|---|---|---|---|---|\n";
        }
        out += "| " + std::to_string(++number) + " | " + c.variant + " | " + shown(c.firstTrip) +
               " | " + shown(c.trial5) + " | " + std::to_string(c.cappedLegs) + " / " +
               std::to_string(c.legs) + " |\n";
    }
    return out;
}

void renderAblationFigure(const std::vector<AblationCell>& cells, const QString& out) {
    std::vector<std::string> arenas;
    for (const AblationCell& c : cells)
        if (std::find(arenas.begin(), arenas.end(), c.arena) == arenas.end())
            arenas.push_back(c.arena);
    std::vector<PlotSpec> plots;
    for (const std::string& arena : arenas) {
        PlotSpec spec;
        spec.title = QString::fromStdString(arena);
        spec.xLabel = QStringLiteral("rule variant (# in docs/paper-fidelity.md)");
        spec.yLabel = QStringLiteral("steps (log)");
        spec.logY = true;
        PlotSeries first{QStringLiteral("first trip"), {}, seriesColour(0)};
        PlotSeries firstLo{QStringLiteral("95 % interval"), {}, seriesColour(0), Qt::DotLine};
        PlotSeries firstHi{QString(), {}, seriesColour(0), Qt::DotLine};
        PlotSeries fifth{QStringLiteral("trial 5"), {}, seriesColour(1)};
        PlotSeries fifthLo{QStringLiteral("95 % interval"), {}, seriesColour(1), Qt::DotLine};
        PlotSeries fifthHi{QString(), {}, seriesColour(1), Qt::DotLine};
        int x = 0;
        for (const AblationCell& c : cells) {
            if (c.arena != arena) continue;
            ++x;
            if (c.firstTrip.runs) {
                first.points.emplace_back(x, c.firstTrip.mean);
                firstLo.points.emplace_back(x, std::max(1.0, c.firstTrip.mean - c.firstTrip.half));
                firstHi.points.emplace_back(x, c.firstTrip.mean + c.firstTrip.half);
            }
            if (c.trial5.runs) {
                fifth.points.emplace_back(x, c.trial5.mean);
                fifthLo.points.emplace_back(x, std::max(1.0, c.trial5.mean - c.trial5.half));
                fifthHi.points.emplace_back(x, c.trial5.mean + c.trial5.half);
            }
        }
        spec.series = {first, firstLo, firstHi, fifth, fifthLo, fifthHi};
        plots.push_back(spec);
    }
    if (plots.empty()) throw BadInput("figure ablation: the CSV has no rows");
    savePng(renderPlots(plots, 2, QSize(720, 420)), out);
}

namespace {

// The arenas in the order of the CSV, and each arena's reference variant (or nullptr).
std::vector<std::string> arenasOf(const std::vector<AblationCell>& cells) {
    std::vector<std::string> arenas;
    for (const AblationCell& c : cells)
        if (std::find(arenas.begin(), arenas.end(), c.arena) == arenas.end())
            arenas.push_back(c.arena);
    return arenas;
}

const AblationCell* referenceOf(const std::vector<AblationCell>& cells, const std::string& arena,
                                const std::string& reference) {
    for (const AblationCell& c : cells)
        if (c.arena == arena && c.variant.rfind(reference, 0) == 0) return &c;
    return nullptr;
}

} // namespace

std::string deadlockRulesTable(const std::vector<AblationCell>& cells,
                               const std::string& reference) {
    std::string out = "| arena | rule | total steps per run | last trial | deadlock events per "
                      "run | capped legs | total × " +
                      reference + " |\n|---|---|---|---|---|---|---|\n";
    for (const std::string& arena : arenasOf(cells)) {
        const AblationCell* ref = referenceOf(cells, arena, reference);
        for (const AblationCell& c : cells) {
            if (c.arena != arena) continue;
            const std::string ratio =
                ref && ref->total.mean > 0 ? fixed(c.total.mean / ref->total.mean, 3) : "–";
            out += "| " + arena + " | " + c.variant + " | " + shown(c.total) + " | " +
                   (c.lastTrial.runs ? "(" + std::to_string(c.lastTrialNumber) + ") " : "") +
                   shown(c.lastTrial) + " | " + shown(c.deadlocks) + " | " +
                   std::to_string(c.cappedLegs) + " / " + std::to_string(c.legs) + " | " + ratio +
                   " |\n";
        }
    }
    return out;
}

void renderDeadlockRulesFigure(const std::vector<AblationCell>& cells, const std::string& reference,
                               const QString& out) {
    const std::vector<std::string> arenas = arenasOf(cells);
    if (arenas.empty()) throw BadInput("figure deadlock-rules: the CSV has no rows");
    std::vector<std::string> rules;
    for (const AblationCell& c : cells)
        if (std::find(rules.begin(), rules.end(), c.variant) == rules.end())
            rules.push_back(c.variant);
    PlotSpec totals;
    totals.title = QStringLiteral("Total steps per run (95 % intervals dotted)");
    totals.xLabel = QStringLiteral("arena (# in docs/team-rules.md)");
    totals.yLabel = QStringLiteral("steps (log)");
    totals.logY = true;
    PlotSpec ratios;
    ratios.title = QStringLiteral("Total steps as a multiple of the ") +
                   QString::fromStdString(reference) + QStringLiteral(" rule's");
    ratios.xLabel = totals.xLabel;
    ratios.yLabel = QStringLiteral("× ") + QString::fromStdString(reference);
    for (std::size_t r = 0; r < rules.size(); ++r) {
        const QColor colour = seriesColour(static_cast<int>(r));
        PlotSeries mean{QString::fromStdString(rules[r]), {}, colour};
        PlotSeries lo{QString(), {}, colour, Qt::DotLine};
        PlotSeries hi{QString(), {}, colour, Qt::DotLine};
        PlotSeries ratio{QString::fromStdString(rules[r]), {}, colour};
        for (std::size_t a = 0; a < arenas.size(); ++a)
            for (const AblationCell& c : cells) {
                if (c.arena != arenas[a] || c.variant != rules[r] || !c.total.runs) continue;
                const double x = static_cast<double>(a + 1);
                mean.points.emplace_back(x, c.total.mean);
                lo.points.emplace_back(x, std::max(1.0, c.total.mean - c.total.half));
                hi.points.emplace_back(x, c.total.mean + c.total.half);
                if (const AblationCell* ref = referenceOf(cells, arenas[a], reference))
                    if (ref->total.mean > 0)
                        ratio.points.emplace_back(x, c.total.mean / ref->total.mean);
            }
        totals.series.push_back(mean);
        totals.series.push_back(lo);
        totals.series.push_back(hi);
        ratios.series.push_back(ratio);
    }
    ratios.yMin = 0.0;
    savePng(renderPlots({totals, ratios}, 2, QSize(720, 420)), out);
}

} // namespace coopdyna::cli
