#include "simulation/SimulatedRadioLink.h"

#include <algorithm>
#include <stdexcept>

namespace coopdyna::sim {

SimulatedRadioLink::SimulatedRadioLink(int baud, double bitErrorRate, std::uint64_t seed)
    : baud_(baud), bitErrorRate_(bitErrorRate), rng_(seed) {
    if (baud <= 0) throw std::invalid_argument("baud must be positive");
}

void SimulatedRadioLink::write(const std::vector<std::uint8_t>& bytes) {
    if (queue_.empty()) lineFreeAt_ = std::max(lineFreeAt_, now_); // an idle line starts now
    queue_.insert(queue_.end(), bytes.begin(), bytes.end());
}

std::vector<std::uint8_t> SimulatedRadioLink::deliver(double now) {
    now_ = std::max(now_, now);
    const double byteTime = 10.0 / baud_;
    std::vector<std::uint8_t> out;
    while (!queue_.empty() && lineFreeAt_ + byteTime <= now_ + 1e-12) {
        std::uint8_t b = queue_.front();
        queue_.pop_front();
        lineFreeAt_ += byteTime;
        if (bitErrorRate_ > 0)
            for (int bit = 0; bit < 8; ++bit)
                if (rng_.chance(bitErrorRate_)) b = static_cast<std::uint8_t>(b ^ (1u << bit));
        out.push_back(b);
    }
    delivered_ += static_cast<long>(out.size());
    return out;
}

} // namespace coopdyna::sim
