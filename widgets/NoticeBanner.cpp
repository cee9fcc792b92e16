#include "NoticeBanner.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QToolButton>

namespace coopdyna {

NoticeBanner::NoticeBanner(QWidget* parent) : QWidget(parent) {
    setAttribute(Qt::WA_StyledBackground);
    setStyleSheet(QStringLiteral(
        "coopdyna--NoticeBanner { background: #fff4ce; border-bottom: 1px solid #e0c060; }"));
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(10, 4, 4, 4);
    label_ = new QLabel;
    label_->setWordWrap(true);
    label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* close = new QToolButton;
    close->setText(QStringLiteral("✕"));
    close->setAutoRaise(true);
    close->setToolTip(tr("Dismiss"));
    layout->addWidget(label_, 1);
    layout->addWidget(close);
    connect(close, &QToolButton::clicked, this, &QWidget::hide);
    hide();
}

bool NoticeBanner::report(const QString& cause, const QString& message) {
    if (reported_.contains(cause)) return false;
    reported_.insert(cause);
    shownCause_ = cause;
    ++reports_;
    label_->setText(message);
    show();
    return true;
}

void NoticeBanner::clearCause(const QString& cause) {
    reported_.remove(cause);
    // The message on show is resolved: the banner goes (its text stays readable for tests and
    // logs).
    if (cause == shownCause_) {
        shownCause_.clear();
        hide();
    }
}

QString NoticeBanner::text() const {
    return label_->text();
}

} // namespace coopdyna
