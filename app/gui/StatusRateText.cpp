#include "StatusRateText.h"

#include <cmath>

namespace coopdyna {

QString statusRateText(double perSecond) {
    if (!std::isfinite(perSecond) || perSecond <= 0) return QStringLiteral("0 ");
    // The prefix goes with the number ("12.3k planning steps/s", not "12.3 kplanning steps/s").
    if (perSecond >= 1e6) return QStringLiteral("%1M ").arg(perSecond / 1e6, 0, 'f', 2);
    if (perSecond >= 1e3) return QStringLiteral("%1k ").arg(perSecond / 1e3, 0, 'f', 1);
    const int decimals = perSecond >= 10 ? 0 : perSecond >= 1 ? 1 : 2;
    return QString::number(perSecond, 'f', decimals) + ' ';
}

} // namespace coopdyna
