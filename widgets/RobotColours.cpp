#include "RobotColours.h"

#include <array>

namespace coopdyna {

namespace {

struct NamedColour {
    const char* name;
    QRgb rgb;
};

// Distinct hues on white and on a camera image; the first two match the paper's robots.
constexpr std::array<NamedColour, 16> kPalette{{
    {"blue", 0x2850dc},
    {"red", 0xd22828},
    {"green", 0x2ca02c},
    {"orange", 0xff7f0e},
    {"purple", 0x9467bd},
    {"brown", 0x8c564b},
    {"pink", 0xe377c2},
    {"olive", 0xbcbd22},
    {"cyan", 0x17becf},
    {"navy", 0x1f3a70},
    {"maroon", 0x7f1d1d},
    {"teal", 0x0f766e},
    {"gold", 0xc99a06},
    {"violet", 0x6d28d9},
    {"slate", 0x475569},
    {"lime", 0x65a30d},
}};

const NamedColour& entry(int robot) {
    const int i =
        ((robot - 1) % static_cast<int>(kPalette.size()) + static_cast<int>(kPalette.size())) %
        static_cast<int>(kPalette.size());
    return kPalette[static_cast<std::size_t>(i)];
}

} // namespace

QColor robotColour(int robot) {
    return QColor::fromRgb(entry(robot).rgb);
}

QString robotColourName(int robot) {
    return QString::fromLatin1(entry(robot).name);
}

} // namespace coopdyna
