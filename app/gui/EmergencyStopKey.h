// Esc is E-STOP wherever the focus is: an application-wide event filter that sees the key before
// any widget does (an open menu, a dialog, a spin box), so that nothing can swallow it.
#pragma once

#include <QObject>

namespace coopdyna {

class EmergencyStopKey : public QObject {
    Q_OBJECT
public:
    // Installs itself on the application; removed when destroyed.
    explicit EmergencyStopKey(QObject* parent = nullptr);
    ~EmergencyStopKey() override;

    int count() const { return count_; } // E-STOPs triggered by the key (tests)

signals:
    void triggered();

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    bool armed_ = true; // one E-STOP per key press, however many widgets the press travels to
    int count_ = 0;
};

} // namespace coopdyna
