// The pairs of robots close enough to annotate at time t: within 1.5 gamma or in contact.
#pragma once

#include <vector>

#include "render/scene.hpp"

namespace bfsim::render {

struct Pair {
  int i, j;
  double sep;  // [m] centre to centre
  bool contact;
};

// Pairs within 1.5 gamma or in contact at positions p (time t), by a uniform grid of cells at
// least that wide (O(n) for a team whose bodies do not overlap); none at all, without looking,
// when metrics.csv proves every pair apart around t.
std::vector<Pair> near_pairs(const Scene& scene, const std::vector<Vec3>& p, double t);

}  // namespace bfsim::render
