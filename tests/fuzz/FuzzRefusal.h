// The fuzz targets' check of a refusal: it names the source, and a JSON syntax error its place.
#pragma once

#include <QByteArray>
#include <cstdio>
#include <string>

namespace coopdyna::fuzz {

// "SOURCE: what", or "SOURCE:LINE:COL: what" with LINE and COL inside `input` (COL may be one past
// a line's end: the parser points just past the bad token).
inline bool namesTheSource(const std::string& error, const std::string& source,
                           const QByteArray& input) {
    if (error.rfind(source + ":", 0) != 0) return false;
    const std::string rest = error.substr(source.size() + 1);
    if (rest.size() > 1 && rest[0] == ' ') return true;
    long line = 0, col = 0;
    int used = 0;
    if (std::sscanf(rest.c_str(), "%ld:%ld: %n", &line, &col, &used) != 2 || used == 0)
        return false;
    if (static_cast<std::size_t>(used) >= rest.size()) return false; // no message
    const long lines = static_cast<long>(input.count('\n')) + 1;
    return line >= 1 && line <= lines && col >= 1 && col <= input.size() + 1;
}

} // namespace coopdyna::fuzz
