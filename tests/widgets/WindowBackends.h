// The main window's backends by their type, for the tests that drive one (the window itself never
// names them: it asks its RunSession's traits).
#pragma once

#include "GridBackend.h"
#include "MainWindow.h"
#include "RigBackend.h"

#include <stdexcept>

namespace coopdyna {

template <typename Backend> Backend& backendOf(MainWindow& window) {
    RunSession& session = window.session();
    for (int b = 0; b < session.backendCount(); ++b)
        if (auto* found = qobject_cast<Backend*>(&session.backend(b))) return *found;
    throw std::logic_error("the window's session has no such backend");
}
inline GridBackend& gridOf(MainWindow& window) {
    return backendOf<GridBackend>(window);
}
inline RigBackend& rigOf(MainWindow& window) {
    return backendOf<RigBackend>(window);
}

} // namespace coopdyna
