// A real pseudo-terminal pair: a QSerialPort opens the slave path, the simulated robots (or a test)
// the master.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace coopdyna::radio {

class PseudoTerminal {
public:
    PseudoTerminal(); // throws std::runtime_error if the system has no ptys
    ~PseudoTerminal();
    PseudoTerminal(const PseudoTerminal&) = delete;
    PseudoTerminal& operator=(const PseudoTerminal&) = delete;

    const std::string& slavePath() const { return slave_; }
    // Everything readable on the master now (non-blocking).
    std::vector<std::uint8_t> readAvailable();
    // Closes the master: the slave side hangs up, like an unplugged USB radio.
    void close();
    // The master's descriptor (-1 once closed), for a reader that polls it on its own thread.
    int masterFd() const { return master_; }

private:
    int master_ = -1;
    std::string slave_;
};

} // namespace coopdyna::radio
