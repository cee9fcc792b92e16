// The identity colour of each robot in every view (robot 1 blue and robot 2 red, as in the paper).
#pragma once

#include <QColor>

namespace coopdyna {

// `robot` is 1-based; colours repeat after the palette's end.
QColor robotColour(int robot);
QString robotColourName(int robot);

} // namespace coopdyna
