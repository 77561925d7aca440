// The renderer's colours and the names of its colour and label modes (bfsim/render/renderer.hpp).
#include <algorithm>
#include <cmath>

#include "bfsim/render/renderer.hpp"

namespace bfsim {

Rgb leader_colour() { return {31, 119, 180}; }    // blue
Rgb follower_colour() { return {255, 127, 14}; }  // orange
Rgb below_gamma_colour() { return {214, 39, 40}; }
Rgb near_gamma_colour() { return {240, 170, 0}; }

Rgb class_colour(Role role, int k) {
  // Leaders in blues and purples, followers in oranges, greens and browns; never the red of a
  // pair below gamma.
  static const Rgb kLeaders[] = {{31, 119, 180}, {148, 103, 189}, {23, 190, 207}, {57, 59, 121}};
  static const Rgb kFollowers[] = {{255, 127, 14}, {44, 160, 44}, {140, 86, 75}, {188, 189, 34}, {227, 119, 194}};
  if (role == Role::leader) return kLeaders[k % 4];
  return kFollowers[k % 5];
}

Rgb colour_map(double s) {
  // viridis at 9 stops, linearly interpolated.
  static const double kStops[9][3] = {{68, 1, 84},    {71, 45, 123},  {59, 82, 139},   {44, 114, 142}, {33, 145, 140},
                                      {40, 174, 128}, {94, 201, 98},  {173, 220, 48}, {253, 231, 37}};
  s = std::clamp(std::isfinite(s) ? s : 0.0, 0.0, 1.0) * 8;
  const int k = std::min(7, static_cast<int>(s));
  const double f = s - k;
  auto mix = [&](int c) { return static_cast<std::uint8_t>(kStops[k][c] * (1 - f) + kStops[k + 1][c] * f + 0.5); };
  return {mix(0), mix(1), mix(2)};
}

const std::vector<std::string>& colour_modes() {
  static const std::vector<std::string> m{"role", "error", "speed", "saturation"};
  return m;
}
const std::vector<std::string>& label_modes() {
  static const std::vector<std::string> m{"auto", "all", "none"};
  return m;
}

}  // namespace bfsim
