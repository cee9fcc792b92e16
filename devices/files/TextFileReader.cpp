#include "files/TextFileReader.h"

#include <QFile>
#include <QFileInfo>

namespace coopdyna {

TextFile readTextFile(const QString& path, qint64 maxBytes) {
    TextFile out;
    const QString shown = path.isEmpty() ? QStringLiteral("(empty path)") : path;
    QFileInfo info(path);
    if (!info.exists()) {
        out.error = shown.toStdString() + ": no such file";
        return out;
    }
    if (info.isDir()) {
        out.error = shown.toStdString() + ": is a directory, not a file";
        return out;
    }
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly)) {
        out.error = shown.toStdString() + ": cannot open: " + file.errorString().toStdString();
        return out;
    }
    const QByteArray bytes = file.read(maxBytes + 1);
    if (bytes.size() > maxBytes) {
        out.error = shown.toStdString() + ": larger than the limit of " +
                    std::to_string(maxBytes / (1024 * 1024)) + " MiB";
        return out;
    }
    out.text.assign(bytes.constData(), static_cast<std::size_t>(bytes.size()));
    return out;
}

} // namespace coopdyna
