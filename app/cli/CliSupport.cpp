#include "cli/CliSupport.h"

#include <QCoreApplication>
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace coopdyna::cli {

void parseOrThrow(QCommandLineParser& parser, const QStringList& args) {
    if (!parser.parse(args)) throw BadInput(parser.errorText().toStdString());
    if (!parser.positionalArguments().isEmpty())
        throw BadInput("unexpected argument '" +
                       parser.positionalArguments().front().toStdString() + "'");
}

void printHelp(const QCommandLineParser& parser, const QString& command) {
    QString help = parser.helpText();
    const QString program = QCoreApplication::arguments().value(0);
    const qsizetype at = program.isEmpty() ? -1 : help.indexOf(program);
    if (at >= 0 && at < help.indexOf('\n'))
        help.replace(at, program.size(), QStringLiteral("coopdyna-cli ") + command);
    std::fputs(qPrintable(help), stdout);
}

double doubleOption(const QCommandLineParser& parser, const QString& name) {
    bool ok = false;
    const QString text = parser.value(name);
    const double v = text.toDouble(&ok);
    if (!ok || !std::isfinite(v))
        throw BadInput("--" + name.toStdString() + ": '" + text.toStdString() +
                       "' is not a number");
    return v;
}

long long integerOption(const QCommandLineParser& parser, const QString& name, long long min,
                        long long max) {
    bool ok = false;
    const QString text = parser.value(name);
    const long long v = text.toLongLong(&ok);
    if (!ok)
        throw BadInput("--" + name.toStdString() + ": '" + text.toStdString() +
                       "' is not a whole number");
    if (v < min || v > max)
        throw BadInput("--" + name.toStdString() + ": " + std::to_string(v) + " is outside " +
                       std::to_string(min) + ".." + std::to_string(max));
    return v;
}

std::uint64_t unsignedOption(const QCommandLineParser& parser, const QString& name) {
    bool ok = false;
    const QString text = parser.value(name);
    const qulonglong v = text.toULongLong(&ok);
    if (!ok || text.startsWith('-'))
        throw BadInput("--" + name.toStdString() + ": '" + text.toStdString() +
                       "' is not a non-negative whole number");
    return v;
}

ProgressBar::ProgressBar(QString label)
    : label_(std::move(label)), enabled_(isatty(fileno(stderr))) {}

ProgressBar::~ProgressBar() {
    if (enabled_ && shown_ >= 0) std::fputs("\n", stderr);
}

void ProgressBar::update(double fraction) {
    if (!enabled_) return;
    const int width = 30;
    const int filled = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * width));
    const int percent = static_cast<int>(std::lround(fraction * 100));
    if (percent == shown_) return;
    shown_ = percent;
    std::fprintf(stderr, "\r%s [%s%s] %3d%%", qPrintable(label_), std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), percent);
    std::fflush(stderr);
}

} // namespace coopdyna::cli
