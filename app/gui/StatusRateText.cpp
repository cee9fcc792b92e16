#include "StatusRateText.h"

#include <cmath>

namespace coopdyna {

QString statusRateText(double perSecond) {
    if (!std::isfinite(perSecond) || perSecond <= 0) return QStringLiteral("0 ");
    if (perSecond >= 1e6) return QStringLiteral("%1 M").arg(perSecond / 1e6, 0, 'f', 2);
    if (perSecond >= 1e3) return QStringLiteral("%1 k").arg(perSecond / 1e3, 0, 'f', 1);
    const int decimals = perSecond >= 10 ? 0 : perSecond >= 1 ? 1 : 2;
    return QString::number(perSecond, 'f', decimals) + ' ';
}

} // namespace coopdyna
