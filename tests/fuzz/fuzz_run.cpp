// libFuzzer target: valid-but-extreme scenarios into a short run. The bytes choose tiny or huge
// T, a tick near T, near-coincident and near-collinear robots (near-singular B_ff), extreme S and
// gains, d = 2 or 3. Every accepted scenario must simulate without a crash, and every figure in
// the summary must be finite (or the run must say why it stopped).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "bfsim/sim/simulate.hpp"

namespace {
struct Bytes {
  const std::uint8_t* p;
  std::size_t n, k = 0;
  double unit() { return k < n ? p[k++] / 255.0 : 0.5; }                 // [0, 1]
  double log_range(double lo, double hi) { return lo * std::pow(hi / lo, unit()); }
  int pick(int m) { return static_cast<int>(unit() * (m - 1) + 0.5); }
};
std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b{data, size};
  const int d = 2 + b.pick(2);
  const int followers = 1 + b.pick(4);
  const double T = b.log_range(1e-3, 1e3);
  const double tick = T * b.log_range(1e-4, 1.0);  // up to tick = T
  const double step = tick / (1 + b.pick(4));
  const double duration = std::min(T * b.log_range(0.1, 50.0), 1500 * tick);
  const double radius = b.log_range(1e-3, 1.0);
  std::string y = "name: fuzz\ndimension: " + std::to_string(d) + "\nduration: " + num(duration) + "\n";
  y += "controller: {law: " + std::string(b.unit() < 0.8 ? "finite_time" : "proportional") + ", a: " +
       num(b.log_range(1e-3, 1e4)) + ", b: " + num(b.log_range(1e-3, 1e4)) + ", h: " + num(b.log_range(0.1, 50)) +
       ", T: " + num(T) + ", tick: " + num(tick) + "}\n";
  y += "collision: {gamma: " + num(b.unit() * 4 * radius) + ", radius: " + num(radius) + "}\n";
  y += "physics: {step: " + num(step) + ", motor_tau: " + num(step * b.log_range(1, 100)) +
       ", max_force: " + num(b.log_range(1e-2, 1e6)) + "}\n";
  y += "graph: complete\nrobots:\n";
  auto pos = [&](double scale) {
    std::string s = "[" + num((b.unit() - 0.5) * scale) + ", " + num((b.unit() - 0.5) * scale);
    if (d == 3) s += ", " + num((b.unit() - 0.5) * scale * b.unit());  // often nearly planar
    return s + "]";
  };
  const double spread = radius * b.log_range(2.5, 1e4);
  y += "  - {name: L1, role: leader, start: " + pos(spread) + "}\n";
  y += "  - {name: L2, role: leader, start: " + pos(spread) + "}\n";
  for (int i = 0; i < followers; ++i) {
    y += "  - {name: F" + std::to_string(i) + ", role: follower, start: " + pos(spread) + ", target: " + pos(spread) +
         ", S: [" + num(b.log_range(1e-4, 1e4)) + ", " + num(b.log_range(1e-4, 1e4)) + (d == 3 ? ", 1" : "") + "]}\n";
  }
  bfsim::Scenario sc;
  try {
    sc = bfsim::parse_scenario(y, "fuzz_run.yaml");
  } catch (const bfsim::InputError&) {
    return 0;  // e.g. overlapping starts: rejected, fine
  }
  const bfsim::Model m = bfsim::make_model(sc, /*allow_nonunique=*/true);
  const bfsim::Summary s = bfsim::simulate(m);
  if (s.status == bfsim::RunStatus::completed) {
    for (double v : {s.error_initial, s.error_final.value_or(std::nan("")), s.min_separation, s.min_clearance, s.max_control_norm,
                     s.max_control_rate}) {
      if (!std::isfinite(v)) std::abort();
    }
  } else if (s.status != bfsim::RunStatus::numerical_failure) {
    std::abort();
  }
  return 0;
}
