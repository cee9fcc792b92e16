// Keeps a GUI test's settings and data apart from the user's: test locations, empty settings.
#pragma once

#include <QCoreApplication>
#include <QSettings>
#include <QStandardPaths>
#include <QTemporaryDir>

namespace coopdyna::testing {

// The settings file is the process's own (in a temporary folder): GUI tests run side by side
// (ctest -j, or two builds' suites at once) must not read or clear each other's settings, which
// the one shared test-mode file let them do.
inline void useTestSettings() {
    QStandardPaths::setTestModeEnabled(true);
    static QTemporaryDir settingsDir;
    QSettings::setDefaultFormat(QSettings::IniFormat);
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settingsDir.path());
    QCoreApplication::setOrganizationName(QStringLiteral("coopdyna-tests"));
    QCoreApplication::setApplicationName(QStringLiteral("coopdyna-tests"));
    QSettings().clear();
}

} // namespace coopdyna::testing
