#include "files/JsonObjectText.h"

#include <QJsonDocument>
#include <QJsonParseError>

namespace coopdyna {

std::pair<int, int> lineAndColumn(const QByteArray& text, qsizetype offset) {
    int line = 1, col = 1;
    for (qsizetype i = 0; i < offset && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++line;
            col = 1;
        } else {
            ++col;
        }
    }
    return {line, col};
}

JsonObjectParse parseJsonObject(const QByteArray& json, const std::string& source) {
    QJsonParseError error{};
    const QJsonDocument doc = QJsonDocument::fromJson(json, &error);
    if (error.error != QJsonParseError::NoError) {
        // Qt reports a byte offset; an operator's editor wants the line and column.
        const auto [line, col] = lineAndColumn(json, error.offset);
        return {std::nullopt, source + ":" + std::to_string(line) + ":" + std::to_string(col) +
                                  ": " + error.errorString().toStdString()};
    }
    if (!doc.isObject()) return {std::nullopt, source + ": the top level must be an object"};
    return {doc.object(), {}};
}

} // namespace coopdyna
