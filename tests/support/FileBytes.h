// A test's look at a file: its whole contents, or nothing when it cannot be read.
#pragma once

#include <QByteArray>
#include <QFile>
#include <QString>

namespace coopdyna::testing {

inline QByteArray fileBytes(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

} // namespace coopdyna::testing
