// The radio link's settings, captured where the operator sets them and applied at the next connect.
#pragma once

#include <QString>

namespace coopdyna::radio {

struct RadioLinkSettings {
    QString portName;         // e.g. /dev/ttyUSB0, or the pty coopdyna-robotsim prints
    int baud = 1200;          // 8N1
    int robots = 1;           // commands in each round of frames (1..64)
    int pollIntervalMs = 2;   // how often the pacer looks whether the link is free
    int reconnectMinMs = 200; // first retry after the port disappears; doubles up to the max
    int reconnectMaxMs = 3200;
};

} // namespace coopdyna::radio
