// Reads a whole text file through Qt with the project's size limit, naming the problem on failure.
#pragma once

#include <QString>
#include <optional>
#include <string>

namespace coopdyna {

inline constexpr qint64 kMaxInputFileBytes = 16 * 1024 * 1024;

struct TextFile {
    std::string text;
    std::string error; // empty on success
};

TextFile readTextFile(const QString& path, qint64 maxBytes = kMaxInputFileBytes);

} // namespace coopdyna
