// Reads the plain-text correspondence list of `coopdyna-cli calibrate`: one `u v x y` per line.
#pragma once

#include "vision/HomographyCalibration.h"

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace coopdyna {

// A malformed line, located as `source:line:col: problem` (1-based).
class PointsFormatError : public std::runtime_error {
public:
    PointsFormatError(const std::string& source, int line, int column, const std::string& what);
    int line() const { return line_; }
    int column() const { return column_; }

private:
    int line_;
    int column_;
};

// `u v x y` (pixels, metres) separated by blanks; `#` starts a comment; blank lines are skipped.
std::vector<PointPair> parseCalibrationPoints(std::string_view text, const std::string& source);

} // namespace coopdyna
