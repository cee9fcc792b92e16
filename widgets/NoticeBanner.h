// A non-modal banner over the main view for problems the operator must see: one line per active
// cause, every one listed until it is cleared (the camera gone and the radio lost together).
#pragma once

#include "NoticeKey.h"

#include <QStringList>
#include <QWidget>
#include <vector>

class QLabel;

namespace coopdyna {

class NoticeBanner : public QWidget {
    Q_OBJECT
public:
    explicit NoticeBanner(QWidget* parent = nullptr);

    // Shows `message` as the line of `cause`. A cause already listed with the same message is a
    // repeat: nothing changes and false is returned (the window flashes it in the status bar). A
    // listed cause with a new message has its line replaced (a second bad maze replaces the
    // first's error). Returns true if the banner shows something new.
    bool report(const NoticeKey& cause, const QString& message);
    // The cause is resolved: its line goes (the banner with it when it was the last), and a new
    // occurrence is reported again.
    void clearCause(const NoticeKey& cause);
    // Clears every listed refusal (WindowCause::Refused…): they are stale once the state changes.
    void clearRefusals();
    bool isActive(const NoticeKey& cause) const;
    // The listed causes, in the order they came.
    const std::vector<NoticeKey>& causes() const { return causes_; }
    int reportCount() const { return reports_; }
    // The lines shown, one per active cause, in the order they came; when none is active, the
    // last line that was shown (readable for tests and logs).
    QString text() const;

private:
    void refresh();

    QLabel* label_;
    std::vector<NoticeKey> causes_;
    QStringList messages_;
    QString last_;
    int reports_ = 0;
};

} // namespace coopdyna
