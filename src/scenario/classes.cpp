#include "bfsim/scenario/classes.hpp"

#include "bfsim/scenario/body_shape.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <tuple>

#include "text.hpp"

namespace bfsim {

Vec3 color_of(const Scenario& sc, int i) {
  const RobotSpec& r = sc.robots[i];
  if (r.color) return *r.color;
  return r.role == Role::leader ? kLeaderColor : kFollowerColor;
}

namespace {

std::string hex(const Vec3& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(std::lround(c[0] * 255)),
                static_cast<int>(std::lround(c[1] * 255)), static_cast<int>(std::lround(c[2] * 255)));
  return buf;
}

std::string label(const RobotClass& k) {
  using spec_text::fmt_num;
  std::string s = to_string(k.shape);
  switch (k.shape) {
    case Shape::sphere: s += " r=" + fmt_num(k.dims[0]); break;
    case Shape::cylinder: s += " r=" + fmt_num(k.dims[0]) + " h=" + fmt_num(k.dims[1]); break;
    case Shape::box:
      s += " " + fmt_num(k.dims[0]) + "x" + fmt_num(k.dims[1]) + "x" + fmt_num(k.dims[2]);
      break;
    case Shape::mesh: s += " " + std::filesystem::path(k.mesh).filename().string(); break;
  }
  return s + " " + hex(k.color);
}

}  // namespace

RobotClasses robot_classes(const Scenario& sc) {
  RobotClasses out;
  using Key = std::tuple<int, double, double, double, std::string, double, double, double>;
  std::map<Key, int> index;
  for (int i = 0; i < sc.n(); ++i) {
    RobotClass k;
    const BodyShape body = body_shape(sc, i);
    k.shape = body.kind;
    switch (body.kind) {
      case Shape::sphere: k.dims = Vec3(body.radius, 0, 0); break;
      case Shape::cylinder: k.dims = Vec3(body.radius, body.height, 0); break;
      case Shape::box: k.dims = body.size; break;
      case Shape::mesh: k.mesh = body.mesh_file; break;
    }
    k.color = color_of(sc, i);
    const Key key{static_cast<int>(k.shape), k.dims[0], k.dims[1], k.dims[2], k.mesh,
                  k.color[0], k.color[1], k.color[2]};
    const auto [it, fresh] = index.emplace(key, static_cast<int>(out.classes.size()));
    if (fresh) {
      k.label = label(k);
      out.classes.push_back(std::move(k));
    }
    out.classes[it->second].members.push_back(i);
    out.class_of.push_back(it->second);
  }
  return out;
}

}  // namespace bfsim
