// The table of leader-motion kinds (motion_kinds.hpp) and LeaderMotion::position, its one use
// outside the scenario folder (formation/motion.cpp drives kinematic leaders with it).
#include "motion_kinds.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <stdexcept>

namespace bfsim {

namespace motion_kinds {

// Each defined in its own src/scenario/motions/<kind>.cpp.
extern const MotionSchema kVelocity;
extern const MotionSchema kWaypoints;
extern const MotionSchema kCircle;
extern const MotionSchema kEllipse;

namespace {

// In kMotionKinds' order (a test checks each entry's kind and that every kind has one).
constexpr std::array<const MotionSchema*, 4> kTable = {&kVelocity, &kWaypoints, &kCircle, &kEllipse};
static_assert(kTable.size() == std::size(kMotionKinds), "one table entry per motion kind");

}  // namespace

std::span<const MotionSchema* const> all() { return kTable; }

const MotionSchema& of(MotionKind k) {
  const std::size_t i = static_cast<std::size_t>(k) - 1;  // kTable[0] is kind 1 (none has no entry)
  if (i < kTable.size() && kTable[i]->kind == k) return *kTable[i];
  throw std::logic_error("motion kind without a table entry");  // none, or a kind not in kTable
}

std::string names() {
  std::string out;
  for (std::size_t k = 0; k < kTable.size(); ++k) {
    out += k == 0 ? "" : (k + 1 == kTable.size() ? " or " : ", ");
    out += kTable[k]->name;
  }
  return out;
}

void write_vector(YAML::Emitter& y, const Vec3& v, int d) {
  y << YAML::Flow << YAML::BeginSeq;
  for (int k = 0; k < d; ++k) y << v[k];
  y << YAML::EndSeq;
}

}  // namespace motion_kinds

Vec3 LeaderMotion::position(const Vec3& start_W, double t) const {
  return present() ? motion_kinds::of(kind).position(*this, start_W, t) : start_W;
}

}  // namespace bfsim
