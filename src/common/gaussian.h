// Standard normal draws that are the same on every platform: a seeded 64-bit Mersenne Twister
// (whose bits the standard fixes) and our own Box-Muller (std::normal_distribution's draws
// differ between standard libraries). One per noise source; draws in call order.
#pragma once
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace phrisim {

class Gaussian {
 public:
  explicit Gaussian(uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    constexpr double k2pow53 = 1.0 / 9007199254740992.0;
    const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * k2pow53;  // (0, 1]
    const double u2 = static_cast<double>(rng_() >> 11) * k2pow53;          // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    have_spare_ = true;
    return r * std::cos(a);
  }

 private:
  std::mt19937_64 rng_;
  double spare_ = 0;
  bool have_spare_ = false;
};

}  // namespace phrisim
