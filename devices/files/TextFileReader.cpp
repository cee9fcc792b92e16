#include "files/TextFileReader.h"

#include <QFile>
#include <QFileInfo>
#include <algorithm>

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
    // In chunks up to one byte past the limit: QFile::read(n) allocates n bytes up front, which for
    // the 16 MiB limit cost a 16 MiB allocation per file read, however small the file.
    QByteArray bytes;
    while (bytes.size() <= maxBytes) {
        const QByteArray chunk =
            file.read(std::min<qint64>(qint64(1) << 16, maxBytes + 1 - bytes.size()));
        if (chunk.isEmpty()) break;
        bytes += chunk;
    }
    if (bytes.size() > maxBytes) {
        out.error = shown.toStdString() + ": larger than the limit of " +
                    std::to_string(maxBytes / (1024 * 1024)) + " MiB";
        return out;
    }
    out.text.assign(bytes.constData(), static_cast<std::size_t>(bytes.size()));
    return out;
}

} // namespace coopdyna
