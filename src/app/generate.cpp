#include "bfsim/app/generate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "bfsim/core/bearing.hpp"

namespace bfsim {

namespace {

// splitmix64: a tiny, fully specified generator, so the same seed gives the same file
// whatever the standard library (std:: distributions are implementation-defined).
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

std::vector<Vec3> lattice(int n, int d, double s) {
  std::vector<Vec3> p;
  if (d == 2) {
    // Triangular lattice, rows offset by half a spacing, about square overall.
    const int cols = static_cast<int>(std::ceil(std::sqrt(n * 2 / std::sqrt(3.0))));
    for (int k = 0; static_cast<int>(p.size()) < n; ++k) {
      const int row = k / cols, col = k % cols;
      p.emplace_back(s * (col + (row % 2) * 0.5), s * row * std::sqrt(3.0) / 2, 0.0);
    }
  } else {
    // FCC: cubic grid of step s / sqrt(2), keeping points with i + j + k even.
    const double a = s / std::sqrt(2.0);
    const int side = static_cast<int>(std::ceil(std::cbrt(2.0 * n)));
    for (int k = 0; static_cast<int>(p.size()) < n; ++k) {
      for (int j = 0; j < side && static_cast<int>(p.size()) < n; ++j) {
        for (int i = 0; i < side && static_cast<int>(p.size()) < n; ++i) {
          if ((i + j + k) % 2 == 0) p.emplace_back(a * i, a * j, a * k);
        }
      }
    }
  }
  return p;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

}  // namespace

std::string generate_scenario(const GenerateOptions& opt) {
  if (opt.robots < 3) throw std::invalid_argument("--robots must be at least 3");
  if (opt.dimension != 2 && opt.dimension != 3) throw std::invalid_argument("--dimension must be 2 or 3");
  if (opt.leaders < 2 || opt.leaders >= opt.robots) {
    throw std::invalid_argument("--leaders must be at least 2 and fewer than --robots");
  }
  const int n = opt.robots, d = opt.dimension;
  const double s = opt.spacing;
  const double offset = opt.offset > 0 ? opt.offset : 0.15 * s;
  if (offset > 0.3 * s) throw std::invalid_argument("--offset must be at most 0.3 spacing (bodies would overlap)");
  const std::vector<Vec3> target = lattice(n, d, s);

  // Leaders by farthest-point sampling from robot 0: spread over the formation.
  std::vector<int> leaders{0};
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  while (static_cast<int>(leaders.size()) < opt.leaders) {
    if (opt.stop && opt.stop->load(std::memory_order_relaxed)) return {};  // ~n operations a leader
    const Vec3& last = target[leaders.back()];
    int far = 0;
    for (int i = 0; i < n; ++i) {
      dist[i] = std::min(dist[i], (target[i] - last).norm());
      if (dist[i] > dist[far]) far = i;
    }
    leaders.push_back(far);
  }
  std::vector<bool> is_leader(n, false);
  for (int l : leaders) is_leader[l] = true;

  // Neighbours within 1.01 spacings: a grid hash keeps this linear in n.
  std::vector<std::pair<int, int>> edges;
  {
    const double cell = 1.01 * s;
    std::vector<std::pair<std::int64_t, int>> keyed;
    auto key = [&](const Vec3& p) {
      const auto cx = static_cast<std::int64_t>(std::floor(p.x() / cell));
      const auto cy = static_cast<std::int64_t>(std::floor(p.y() / cell));
      const auto cz = static_cast<std::int64_t>(std::floor(p.z() / cell));
      return (cx * 73856093) ^ (cy * 19349663) ^ (cz * 83492791);
    };
    for (int i = 0; i < n; ++i) keyed.push_back({key(target[i]), i});
    std::sort(keyed.begin(), keyed.end());
    auto bucket = [&](std::int64_t k) {
      auto lo = std::lower_bound(keyed.begin(), keyed.end(), std::make_pair(k, -1));
      std::vector<int> out;
      for (; lo != keyed.end() && lo->first == k; ++lo) out.push_back(lo->second);
      return out;
    };
    for (int i = 0; i < n; ++i) {
      const Vec3& p = target[i];
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = (d == 3 ? -1 : 0); dz <= (d == 3 ? 1 : 0); ++dz) {
            for (int j : bucket(key(p + cell * Vec3(dx, dy, dz)))) {
              if (j <= i || (is_leader[i] && is_leader[j])) continue;
              if ((target[j] - p).norm() < 1.01 * s) edges.push_back({i, j});
            }
          }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  }

  Rng rng{opt.seed};
  std::string y;
  y.reserve(static_cast<std::size_t>(n) * 90 + edges.size() * 24 + 1024);
  const std::string name = "lattice" + std::to_string(d) + "d_" + std::to_string(n) + "_s" + std::to_string(opt.seed);
  y += "# Generated by: bfsim generate --robots " + std::to_string(n) + " --dimension " + std::to_string(d) +
       " --leaders " + std::to_string(opt.leaders) + " --seed " + std::to_string(opt.seed) + " --offset " +
       num(offset) + "\n";
  y += std::string("# ") + (d == 2 ? "Triangulated lattice" : "Face-centred-cubic lattice") + ", spacing " +
       num(s) + " m, " + std::to_string(edges.size()) + " edges (neighbours within 1.01 spacings).\n";
  y += "name: " + name + "\ndimension: " + std::to_string(d) + "\nduration: 25\n";
  y += "controller: {law: finite_time, a: 1, b: 4, h: 4, T: 20, tick: 0.01}\n";
  y += "collision: {gamma: " + num(0.4 * s) + ", radius: " + num(0.1 * s) + "}\n";
  y += "record: {every: 10}\n";
  y += "expect: {convergence_time_max: 20, error_at_T_max: 1.0e-3, min_separation_min: " + num(0.4 * s) +
       ", contacts_max: 0}\n";
  y += "graph:\n  edges:\n";
  auto rname = [&](int i) { return (is_leader[i] ? "L" : "F") + std::to_string(i); };
  for (const auto& [i, j] : edges) y += "    - [" + rname(i) + ", " + rname(j) + "]\n";
  y += "robots:\n";
  for (int i = 0; i < n; ++i) {
    auto vec = [&](const Vec3& v) {
      std::string out = "[" + num(v.x()) + ", " + num(v.y());
      if (d == 3) out += ", " + num(v.z());
      return out + "]";
    };
    if (is_leader[i]) {
      y += "  - {name: " + rname(i) + ", role: leader, start: " + vec(target[i]) + "}\n";
      continue;
    }
    // Uniform offset in the d-ball of radius `offset` (rejection sampling).
    Vec3 o;
    do {
      o = Vec3(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, d == 3 ? 2 * rng.uniform() - 1 : 0.0);
    } while (o.squaredNorm() > 1);
    const double sx = 0.5 + 1.5 * rng.uniform(), sy = 0.5 + 1.5 * rng.uniform(), sz = 0.5 + 1.5 * rng.uniform();
    std::string S = "[" + num(sx) + ", " + num(sy) + (d == 3 ? ", " + num(sz) : std::string()) + "]";
    y += "  - {name: " + rname(i) + ", role: follower, start: " + vec(target[i] + offset * o) +
         ", target: " + vec(target[i]) + ", S: " + S + "}\n";
  }
  return y;
}

}  // namespace bfsim
