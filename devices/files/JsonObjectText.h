// Parses the text of a JSON file into its top-level object, naming a syntax error SOURCE:LINE:COL.
#pragma once

#include <QByteArray>
#include <QJsonObject>
#include <optional>
#include <stdexcept>
#include <string>

namespace coopdyna {

struct JsonObjectParse {
    std::optional<QJsonObject> object;
    std::string
        error; // "SOURCE:LINE:COL: what" (syntax) or "SOURCE: the top level must be an object"
};

// The line (from 1) and column (from 1, in bytes) of byte `offset` in `text`.
std::pair<int, int> lineAndColumn(const QByteArray& text, qsizetype offset);

JsonObjectParse parseJsonObject(const QByteArray& json, const std::string& source);

// Thrown by a file reader's field checks: the message names the field and what is wrong with it.
class JsonFieldError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace coopdyna
