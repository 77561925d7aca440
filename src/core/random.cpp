#include "bfsim/core/random.hpp"

#include <cmath>

namespace bfsim {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

RandomStreams::RandomStreams(std::uint64_t seed) : seed_(seed) {
  for (int k = 0; k < static_cast<int>(Stream::count); ++k) {
    engines_[k].seed(splitmix64(splitmix64(seed) + static_cast<std::uint64_t>(k)));
  }
}

double RandomStreams::uniform(Stream s) {
  return static_cast<double>(engine(s)() >> 11) * 0x1.0p-53;
}

double RandomStreams::normal(Stream s) {
  for (;;) {
    const double x = 2 * uniform(s) - 1, y = 2 * uniform(s) - 1;
    const double r2 = x * x + y * y;
    if (r2 > 0 && r2 < 1) return x * std::sqrt(-2 * std::log(r2) / r2);
  }
}

}  // namespace bfsim
