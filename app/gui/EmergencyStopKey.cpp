#include "EmergencyStopKey.h"

#include <QCoreApplication>
#include <QKeyEvent>
#include <QTimer>

namespace coopdyna {

EmergencyStopKey::EmergencyStopKey(QObject* parent) : QObject(parent) {
    QCoreApplication::instance()->installEventFilter(this);
}

EmergencyStopKey::~EmergencyStopKey() {
    if (QCoreApplication::instance()) QCoreApplication::instance()->removeEventFilter(this);
}

bool EmergencyStopKey::eventFilter(QObject* watched, QEvent* event) {
    // The press itself (not the shortcut-override probe, not auto-repeat). It is not eaten: a menu
    // still closes, a dialog still sees its Esc; the robots are stopped first.
    if (event->type() == QEvent::KeyPress) {
        const auto* key = static_cast<QKeyEvent*>(event);
        if (key->key() == Qt::Key_Escape && !key->isAutoRepeat() && armed_) {
            // A key press is delivered to a window, then to the focus widget and up its parents:
            // one E-STOP for all of them; re-armed once this delivery is over.
            armed_ = false;
            QTimer::singleShot(0, this, [this] { armed_ = true; });
            ++count_;
            emit triggered();
        }
    }
    return QObject::eventFilter(watched, event);
}

} // namespace coopdyna
