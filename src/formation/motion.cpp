// Leader paths, the rotation of g*(t), and the moving target p*_f(t) = -B_ff^-1 B_fl p_l(t).
#include "bfsim/formation/motion.hpp"

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bfsim {

namespace {

constexpr double kDeg = std::numbers::pi / 180;

Mat3 rot_z(double angle) {
  Mat3 R = Mat3::Identity();
  const double c = std::cos(angle), s = std::sin(angle);
  R(0, 0) = c;
  R(0, 1) = -s;
  R(1, 0) = s;
  R(1, 1) = c;
  return R;
}

// The maneuver's elapsed time tau = clamp(t - from, 0, until - from) [s].
double maneuver_tau(const ManeuverSpec& mv, double t) {
  return std::clamp(t - mv.from, 0.0, mv.until - mv.from);
}

Vec3 leaders_centroid(const Scenario& sc) {
  Vec3 c = Vec3::Zero();
  int nl = 0;
  for (const RobotSpec& r : sc.robots) {
    if (r.role != Role::leader) continue;
    c += r.start_W;
    ++nl;
  }
  return nl > 0 ? Vec3(c / nl) : c;
}

Vec3 position_with(const Scenario& sc, int i, double t, const Vec3& c0) {
  const RobotSpec& r = sc.robots[i];
  if (sc.maneuver.present && r.role == Role::leader) {
    const ManeuverSpec& mv = sc.maneuver;
    const double tau = maneuver_tau(mv, t);
    Vec3 p = c0 + mv.translate_W * tau + (1 + mv.scale_rate * tau) * (rot_z(mv.rotate_deg_s * kDeg * tau) * (r.start_W - c0));
    if (sc.dimension == 2) p.z() = 0;
    return p;
  }
  return r.motion.position(r.start_W, t);  // the motion kind's path (scenario/motion_kinds)
}
}  // namespace

Vec3 leader_position(const Scenario& sc, int i, double t) {
  return position_with(sc, i, t, sc.maneuver.present ? leaders_centroid(sc) : Vec3::Zero());
}

void leader_positions(const Scenario& sc, double t, std::vector<Vec3>& p_W) {
  p_W.resize(sc.robots.size());
  const Vec3 c0 = sc.maneuver.present ? leaders_centroid(sc) : Vec3::Zero();
  for (int i = 0; i < sc.n(); ++i) {
    if (sc.robots[i].role == Role::leader) p_W[i] = position_with(sc, i, t, c0);
  }
}

bool g_star_rotates(const Scenario& sc) { return sc.maneuver.present && sc.maneuver.rotate_deg_s != 0; }

Mat3 g_star_rotation(const Scenario& sc, double t) {
  if (!g_star_rotates(sc)) return Mat3::Identity();
  return rot_z(sc.maneuver.rotate_deg_s * kDeg * maneuver_tau(sc.maneuver, t));
}

struct MovingTargets::Impl {
  int d = 2;
  std::vector<int> leaders, followers;
  Eigen::SparseMatrix<double> B_fl;  // d n_f x d n_l, at t = 0
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;  // B_ff(0), factored once
  bool rotates = false;
};

MovingTargets::MovingTargets(const Scenario& sc, const Formation& f) {
  auto impl = std::make_shared<Impl>();
  const int d = f.d;
  impl->d = d;
  impl->leaders = f.leaders;
  impl->followers = f.followers;
  impl->rotates = g_star_rotates(sc);
  std::vector<int> leader_slot(f.n, -1);
  for (std::size_t k = 0; k < f.leaders.size(); ++k) leader_slot[f.leaders[k]] = static_cast<int>(k);
  std::vector<Eigen::Triplet<double>> fl;
  for (int col = 0; col < f.B.outerSize(); ++col) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(f.B, col); it; ++it) {
      const int si = f.follower_slot[it.row() / d], lj = leader_slot[it.col() / d];
      if (si < 0 || lj < 0) continue;
      fl.emplace_back(si * d + static_cast<int>(it.row() % d), lj * d + static_cast<int>(it.col() % d), it.value());
    }
  }
  impl->B_fl.resize(static_cast<Eigen::Index>(f.followers.size()) * d, static_cast<Eigen::Index>(f.leaders.size()) * d);
  impl->B_fl.setFromTriplets(fl.begin(), fl.end());
  impl->ldlt.compute(f.B_ff);
  if (impl->ldlt.info() != Eigen::Success) {
    throw std::runtime_error("moving targets: B_ff could not be factored (is the formation unique?)");
  }
  impl_ = std::move(impl);
}

void MovingTargets::targets_at(const Scenario& sc, double t, std::vector<Vec3>& p_star_W) const {
  const Impl& m = *impl_;
  const int d = m.d;
  p_star_W.resize(sc.robots.size());
  const Mat3 R = g_star_rotation(sc, t);
  leader_positions(sc, t, p_star_W);
  Eigen::VectorXd p_l(static_cast<Eigen::Index>(m.leaders.size()) * d);
  for (std::size_t k = 0; k < m.leaders.size(); ++k) {
    const Vec3 p = p_star_W[m.leaders[k]];
    const Vec3 q = m.rotates ? Vec3(R.transpose() * p) : p;  // R^T p_l: the frame of B(0)
    p_l.segment(static_cast<Eigen::Index>(k) * d, d) = q.head(d);
  }
  const Eigen::VectorXd rhs = -(m.B_fl * p_l);
  const Eigen::VectorXd x = m.ldlt.solve(rhs);
  for (std::size_t k = 0; k < m.followers.size(); ++k) {
    Vec3 q = Vec3::Zero();
    q.head(d) = x.segment(static_cast<Eigen::Index>(k) * d, d);
    p_star_W[m.followers[k]] = m.rotates ? Vec3(R * q) : q;
  }
}

MotionUniqueness motion_uniqueness(const Scenario& sc, const Formation& f, int samples) {
  MotionUniqueness out;
  out.samples = samples;
  const int d = f.d;
  const int nf = static_cast<int>(f.followers.size());
  for (int s = 0; s < samples; ++s) {
    const double t = samples > 1 ? sc.duration * s / (samples - 1) : 0.0;
    const Mat3 R = g_star_rotation(sc, t);
    std::vector<Eigen::Triplet<double>> tri;
    for (int k = 0; k < f.m; ++k) {
      const Vec3 g = R * f.g_star[k].g();  // g*(t)
      const Mat3 P = Mat3::Identity() - g * g.transpose();
      const int si = f.follower_slot[f.edges[k].i], sj = f.follower_slot[f.edges[k].j];
      for (int a = 0; a < d; ++a) {
        for (int b = 0; b < d; ++b) {
          if (si >= 0) tri.emplace_back(si * d + a, si * d + b, P(a, b));
          if (sj >= 0) tri.emplace_back(sj * d + a, sj * d + b, P(a, b));
          if (si >= 0 && sj >= 0) {
            tri.emplace_back(si * d + a, sj * d + b, -P(a, b));
            tri.emplace_back(sj * d + a, si * d + b, -P(a, b));
          }
        }
      }
    }
    Eigen::SparseMatrix<double> Bff(nf * d, nf * d);
    Bff.setFromTriplets(tri.begin(), tri.end());
    const double lam = std::max(0.0, lambda_min_psd(Bff, 400));
    if (s == 0 || lam < out.lambda_min_Bff_min) {
      out.lambda_min_Bff_min = lam;
      out.at_t = t;
    }
  }
  out.singular = out.lambda_min_Bff_min <= f.uniqueness.threshold;
  return out;
}

}  // namespace bfsim
