#include "NoticeBanner.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QToolButton>
#include <algorithm>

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

bool NoticeBanner::report(const NoticeKey& cause, const QString& message) {
    const auto it = std::find(causes_.begin(), causes_.end(), cause);
    const qsizetype i = it == causes_.end() ? -1 : it - causes_.begin();
    if (i >= 0 && messages_[i] == message) return false;
    if (i >= 0) {
        messages_[i] = message;
    } else {
        causes_.push_back(cause);
        messages_ << message;
        ++reports_;
    }
    last_ = message;
    refresh();
    show();
    return true;
}

bool NoticeBanner::isActive(const NoticeKey& cause) const {
    return std::find(causes_.begin(), causes_.end(), cause) != causes_.end();
}

void NoticeBanner::clearCause(const NoticeKey& cause) {
    const auto it = std::find(causes_.begin(), causes_.end(), cause);
    if (it == causes_.end()) return;
    messages_.removeAt(it - causes_.begin());
    causes_.erase(it);
    refresh();
}

void NoticeBanner::clearRefusals() {
    for (const NoticeKey& c : std::vector<NoticeKey>(causes_))
        if (isRefusal(c)) clearCause(c);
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
