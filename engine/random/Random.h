// Seeded pseudo-random source: the only randomness in the engine, so a seed fixes a whole run.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>

namespace coopdyna {

// SplitMix64 finaliser: derives independent seeds (run i of seed S, robot r of run i).
constexpr std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

class Random {
public:
    explicit Random(std::uint64_t seed = 1) : engine_(seed) {}

    // Uniform in [0, 1), 53 random bits: identical on every platform (std::mt19937_64 is exact).
    double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

    // Uniform in [0, 1) with full precision near 0: u = k 2^-e with a 53-bit k and the binade e
    // drawn geometrically, so P(u < r) = r to a relative 2^-52 for every r down to ~1e-300 (the
    // exact draw of eq. (1) places its rarest actions there). Never 1.0.
    double uniformFine() {
        int exponent = -64;
        std::uint64_t x = engine_();
        while (x == 0) { // probability 2^-64 per word
            exponent -= 64;
            if (exponent < -1024) return 0.0;
            x = engine_();
        }
        const int zeros = std::countl_zero(x);
        if (zeros > 11) { // fewer than 53 significant bits left: refill from a fresh word
            x = (x << zeros) | (engine_() >> (64 - zeros));
            return std::ldexp(static_cast<double>(x >> 11), exponent - zeros + 11);
        }
        const int drop = 11 - zeros; // keep the 53 leading significant bits
        return std::ldexp(static_cast<double>(x >> drop), exponent + drop);
    }

    // Uniform integer in [0, n) for n > 0 (Lemire's multiply-shift; bias below 2^-32 for our n).
    std::uint32_t below(std::uint32_t n) {
        return static_cast<std::uint32_t>(((engine_() >> 32) * static_cast<std::uint64_t>(n)) >>
                                          32);
    }

    // 64 raw random bits, for callers that split one draw into two (the planner's inner loop).
    std::uint64_t bits() { return engine_(); }

    bool chance(double p) { return uniform() < p; }

    // Standard normal deviate (Box-Muller), written out so the sequence is the same everywhere.
    double normal() {
        const double u1 = 1.0 - uniform(); // (0, 1]
        const double u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    }

    // The engine's full state as text (std::mt19937_64's own format), for checkpoints.
    std::string state() const {
        std::ostringstream out;
        out << engine_;
        return out.str();
    }
    // Restores a state written by state(); false (and unchanged) if `text` is not one.
    bool setState(const std::string& text) {
        std::istringstream in(text);
        std::mt19937_64 e;
        in >> e;
        if (in.fail()) return false;
        engine_ = e;
        return true;
    }

private:
    std::mt19937_64 engine_;
};

} // namespace coopdyna
