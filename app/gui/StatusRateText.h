// The status bar's rates (ticks, planning steps, decisions per second) as short text.
#pragma once

#include <QString>

namespace coopdyna {

// "12.3k ", "250 ", "7.4 ", "0.40 ", "0 ": three significant figures at most, and a rate below one
// a second (a rig's decisions at the start of a trial) is not shown as 0. The prefix (k, M) is
// the number's; the unit follows the space ("12.3k planning steps/s").
QString statusRateText(double perSecond);

} // namespace coopdyna
