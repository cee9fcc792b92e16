#include "vision/CalibrationPointsFormat.h"

#include <charconv>
#include <cmath>

namespace coopdyna {

PointsFormatError::PointsFormatError(const std::string& source, int line, int column,
                                     const std::string& what)
    : std::runtime_error(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                         what),
      line_(line), column_(column) {}

std::vector<PointPair> parseCalibrationPoints(std::string_view text, const std::string& source) {
    static const char* const kNames[4] = {"u (pixels)", "v (pixels)", "x (metres)", "y (metres)"};
    std::vector<PointPair> out;
    int lineNo = 0;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        std::string_view line = text.substr(pos, end - pos);
        ++lineNo;
        pos = end + 1;
        if (const auto hash = line.find('#'); hash != std::string_view::npos)
            line = line.substr(0, hash);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        double v[4] = {};
        int count = 0;
        std::size_t i = 0;
        const auto isBlank = [](char c) { return c == ' ' || c == '\t'; };
        while (true) {
            while (i < line.size() && isBlank(line[i]))
                ++i;
            if (i >= line.size()) break;
            std::size_t j = i;
            while (j < line.size() && !isBlank(line[j]))
                ++j;
            const std::string_view token = line.substr(i, j - i);
            const int column = static_cast<int>(i) + 1;
            if (count == 4)
                throw PointsFormatError(source, lineNo, column,
                                        "unexpected '" + std::string(token) + "' after `u v x y`");
            double value = 0;
            const auto [ptr, ec] =
                std::from_chars(token.data(), token.data() + token.size(), value);
            if (ec != std::errc() || ptr != token.data() + token.size())
                throw PointsFormatError(source, lineNo, column,
                                        std::string(kNames[count]) + ": '" + std::string(token) +
                                            "' is not a number");
            if (!std::isfinite(value))
                throw PointsFormatError(source, lineNo, column,
                                        std::string(kNames[count]) + " is not finite");
            v[count++] = value;
            i = j;
        }
        if (count == 0) {
            if (end == text.size()) break;
            continue;
        }
        if (count < 4)
            throw PointsFormatError(source, lineNo, static_cast<int>(line.size()) + 1,
                                    std::string("missing ") + kNames[count] +
                                        ": each line is `u v x y`");
        out.push_back({Eigen::Vector2d(v[0], v[1]), Eigen::Vector2d(v[2], v[3])});
        if (end == text.size()) break;
    }
    return out;
}

} // namespace coopdyna
