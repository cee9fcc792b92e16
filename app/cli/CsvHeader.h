// The header line of a CSV that a figure reads: opens the file and finds its columns by name.
#pragma once

#include "cli/CliSupport.h"

#include <QByteArray>
#include <QFile>
#include <QList>
#include <string>
#include <utility>

namespace coopdyna::cli {

class CsvHeader {
public:
    // Opens `file` (at `path`) and reads its header line, or throws BadInput "PATH: cannot read".
    // `expected` names the kind of CSV wanted, for the error of a missing column.
    CsvHeader(QFile& file, const QString& path, std::string expected)
        : path_(path.toStdString()), expected_(std::move(expected)) {
        if (!file.open(QIODevice::ReadOnly | QIODevice::Text))
            throw BadInput(path_ + ": cannot read");
        names_ = file.readLine().trimmed().split(',');
    }

    // The column's index, or BadInput "PATH:1: no column 'NAME' (EXPECTED)".
    int column(const char* name) const {
        const int i = optionalColumn(name);
        if (i < 0) throw BadInput(path_ + ":1: no column '" + name + "' (" + expected_ + ")");
        return i;
    }
    // The column's index, or -1 when the CSV has none of that name.
    int optionalColumn(const char* name) const { return static_cast<int>(names_.indexOf(name)); }
    qsizetype size() const { return names_.size(); }

private:
    std::string path_;
    std::string expected_;
    QList<QByteArray> names_;
};

} // namespace coopdyna::cli
