// A real pseudo-terminal pair for tests: the code under test opens the slave path, the test the master.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace coopdyna::testing {

class PtyPair {
public:
    PtyPair();  // throws std::runtime_error if the system has no ptys
    ~PtyPair();
    PtyPair(const PtyPair&) = delete;
    PtyPair& operator=(const PtyPair&) = delete;

    const std::string& slavePath() const { return slave_; }
    // Everything readable on the master now (non-blocking).
    std::vector<std::uint8_t> readAvailable();
    // Closes the master: the slave side hangs up, like an unplugged USB radio.
    void close();

private:
    int master_ = -1;
    std::string slave_;
};

} // namespace coopdyna::testing
