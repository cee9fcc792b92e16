// The simulated 8N1 radio: bytes leave the station queue no faster than baud/10 per second.
#pragma once

#include "random/Random.h"

#include <cstdint>
#include <deque>
#include <vector>

namespace coopdyna::sim {

class SimulatedRadioLink {
public:
    // `bitErrorRate`: each delivered bit is flipped with this probability (seeded).
    SimulatedRadioLink(int baud, double bitErrorRate = 0.0, std::uint64_t seed = 1);

    int baud() const { return baud_; }
    void write(const std::vector<std::uint8_t>& bytes);
    // The bytes that have finished crossing the link by time `now` (s).
    std::vector<std::uint8_t> deliver(double now);
    std::size_t queued() const { return queue_.size(); }
    long delivered() const { return delivered_; }

private:
    int baud_;
    double bitErrorRate_;
    Random rng_;
    std::deque<std::uint8_t> queue_;
    double lineFreeAt_ = 0.0; // when the byte now on the line has been sent
    double now_ = 0.0;
    long delivered_ = 0;
};

} // namespace coopdyna::sim
