// A non-modal banner over the main view for problems the operator must see: each cause once.
#pragma once

#include <QSet>
#include <QWidget>

class QLabel;

namespace coopdyna {

class NoticeBanner : public QWidget {
    Q_OBJECT
public:
    explicit NoticeBanner(QWidget* parent = nullptr);

    // Shows `message` unless `cause` was reported before and not cleared since. Returns true if
    // shown.
    bool report(const QString& cause, const QString& message);
    // The cause is resolved: a new occurrence is reported again.
    void clearCause(const QString& cause);
    int reportCount() const { return reports_; }
    QString text() const;

private:
    QLabel* label_;
    QSet<QString> reported_;
    int reports_ = 0;
    QString shownCause_;
};

} // namespace coopdyna
