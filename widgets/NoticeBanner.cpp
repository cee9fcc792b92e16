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
    label_->setTextFormat(Qt::PlainText);
    auto* close = new QToolButton;
    close->setText(QStringLiteral("✕"));
    close->setAutoRaise(true);
    close->setToolTip(tr("Dismiss (the causes stay listed until they clear)"));
    layout->addWidget(label_, 1);
    layout->addWidget(close);
    connect(close, &QToolButton::clicked, this, &QWidget::hide);
    hide();
}

bool NoticeBanner::report(const QString& cause, const QString& message) {
    const qsizetype i = causes_.indexOf(cause);
    if (i >= 0 && messages_[i] == message) return false;
    if (i >= 0) {
        messages_[i] = message;
    } else {
        causes_ << cause;
        messages_ << message;
        ++reports_;
    }
    last_ = message;
    refresh();
    show();
    return true;
}

void NoticeBanner::clearCause(const QString& cause) {
    const qsizetype i = causes_.indexOf(cause);
    if (i < 0) return;
    causes_.removeAt(i);
    messages_.removeAt(i);
    refresh();
}

void NoticeBanner::clearCausesStartingWith(const QString& prefix) {
    for (const QString& c : QStringList(causes_))
        if (c.startsWith(prefix)) clearCause(c);
}

void NoticeBanner::refresh() {
    if (messages_.isEmpty()) {
        hide();
        return;
    }
    label_->setText(messages_.join('\n'));
}

QString NoticeBanner::text() const {
    return messages_.isEmpty() ? last_ : messages_.join('\n');
}

} // namespace coopdyna
