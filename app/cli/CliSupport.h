// Shared pieces of the coopdyna-cli subcommands: argument parsing with clear errors, exit codes.
#pragma once

#include <QCommandLineParser>
#include <QString>
#include <QStringList>
#include <optional>
#include <stdexcept>
#include <string>

namespace coopdyna::cli {

enum ExitCode { kExitOk = 0, kExitFailure = 1, kExitBadInput = 2 };

// Bad arguments or input: the message goes to stderr and the exit code is 2.
class BadInput : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Parses `args` (the subcommand name first) or throws BadInput naming the problem.
void parseOrThrow(QCommandLineParser& parser, const QStringList& args);
// The command's --help on stdout, its usage line naming it as it is typed: "Usage: coopdyna-cli
// run [options]" (Qt's own names only the program's path).
void printHelp(const QCommandLineParser& parser, const QString& command);

double doubleOption(const QCommandLineParser& parser, const QString& name);
long long integerOption(const QCommandLineParser& parser, const QString& name, long long min,
                        long long max);
std::uint64_t unsignedOption(const QCommandLineParser& parser, const QString& name);

// A progress bar on stderr, shown only when stderr is a terminal.
class ProgressBar {
public:
    explicit ProgressBar(QString label);
    ~ProgressBar();
    void update(double fraction);

private:
    QString label_;
    bool enabled_;
    int shown_ = -1;
};

} // namespace coopdyna::cli
