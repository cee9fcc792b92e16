// Keeps a GUI test's settings and data apart from the user's: test locations, empty settings.
#pragma once

#include <QCoreApplication>
#include <QSettings>
#include <QStandardPaths>

namespace coopdyna::testing {

inline void useTestSettings() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("coopdyna-tests"));
    QCoreApplication::setApplicationName(QStringLiteral("coopdyna-tests"));
    QSettings().clear();
}

} // namespace coopdyna::testing
