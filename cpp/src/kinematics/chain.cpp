#include "screwkit/kinematics/chain.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "screwkit/lie/se3.hpp"

namespace screwkit {

namespace {

constexpr double kTol = 1e-9;

// Checks T is rigid (see lie::is_rigid) and returns it with its last row exactly [0, 0, 0, 1].
Mat4 checked_rigid(Mat4 T, const std::string& what) {
  if (!T.allFinite()) throw std::invalid_argument(what + " contains NaN or infinity");
  if (!lie::is_rigid(T, kTol)) {
    throw std::invalid_argument(what + " is not a rigid transform (expected [[R, p], [0, 0, 0, 1]] with R a rotation to 1e-9)");
  }
  T.row(3) << 0.0, 0.0, 0.0, 1.0;
  return T;
}

// A frame with origin o whose z axis is the unit vector z (x chosen deterministically).
Mat4 frame_on_axis(const Vec3& o, const Vec3& z) {
  const Vec3 e = (std::abs(z.x()) < 0.9) ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = (e - e.dot(z) * z).normalized();
  Mat4 J = Mat4::Identity();
  J.block<3, 1>(0, 0) = x;
  J.block<3, 1>(0, 1) = z.cross(x);
  J.block<3, 1>(0, 2) = z;
  J.block<3, 1>(0, 3) = o;
  return J;
}

Mat4 rot_x(double t) {
  Mat4 T = Mat4::Identity();
  const double c = std::cos(t), s = std::sin(t);
  T(1, 1) = c, T(1, 2) = -s, T(2, 1) = s, T(2, 2) = c;
  return T;
}

Mat4 rot_z(double t) {
  Mat4 T = Mat4::Identity();
  const double c = std::cos(t), s = std::sin(t);
  T(0, 0) = c, T(0, 1) = -s, T(1, 0) = s, T(1, 1) = c;
  return T;
}

Mat4 trans(double x, double y, double z) {
  Mat4 T = Mat4::Identity();
  T.block<3, 1>(0, 3) = Vec3(x, y, z);
  return T;
}

}  // namespace

Chain::Chain(const std::vector<Twist>& screws, const Mat4& home, const std::vector<JointType>& types,
             const std::vector<Mat4>& link_frames)
    : screws_(screws), home_(home), types_(types), link_frames_(link_frames) {
  const int n = static_cast<int>(screws_.size());
  if (n < 1 || n > kMaxDof) {
    throw std::invalid_argument("a chain needs 1 to " + std::to_string(kMaxDof) + " joints, got " +
                                std::to_string(n));
  }
  if (static_cast<int>(types_.size()) != n) {
    throw std::invalid_argument("joint_types has " + std::to_string(types_.size()) +
                                " entries, expected one per screw (" + std::to_string(n) + ")");
  }
  home_ = checked_rigid(home_, "home pose M");
  if (!link_frames_.empty() && static_cast<int>(link_frames_.size()) != n) {
    throw std::invalid_argument("link_frames must hold one pose per joint");
  }
  Vec3 prev_point = Vec3::Zero();
  std::vector<Mat4> joint_frames(n);
  for (int i = 0; i < n; ++i) {
    Twist& s = screws_[i];
    const std::string name = "screw " + std::to_string(i);
    if (!s.allFinite()) throw std::invalid_argument(name + " contains NaN or infinity");
    Vec3 w = s.head<3>(), v = s.tail<3>();
    Vec3 point;
    Vec3 axis;
    if (types_[i] == JointType::Revolute) {
      if (std::abs(w.norm() - 1.0) > kTol || std::abs(w.dot(v)) > kTol) {
        throw std::invalid_argument(name + " is not a revolute screw (expected |ω| = 1 and ω·v = 0)");
      }
      axis = w.normalized();
      v -= axis.dot(v) * axis;
      point = axis.cross(v);  // the point of the axis nearest the base origin
      s << axis, v;
    } else {
      if (w.norm() > kTol || std::abs(v.norm() - 1.0) > kTol) {
        throw std::invalid_argument(name + " is not a prismatic screw (expected ω = 0 and |v| = 1)");
      }
      axis = v.normalized();
      point = prev_point;
      s << Vec3::Zero(), axis;
    }
    prev_point = point;
    joint_frames[i] = frame_on_axis(point, axis);
  }
  if (link_frames_.empty()) {
    link_frames_.resize(n);
    for (int i = 0; i < n; ++i) link_frames_[i] = trans(joint_frames[i](0, 3), joint_frames[i](1, 3), joint_frames[i](2, 3));
  }
  for (int i = 0; i < n; ++i) link_frames_[i] = checked_rigid(link_frames_[i], "link frame " + std::to_string(i));

  steps_.resize(n + 1);
  link_from_joint_.resize(n);
  Mat4 prev = Mat4::Identity();
  for (int i = 0; i <= n; ++i) {
    const Mat4 next = (i < n) ? joint_frames[i] : home_;
    const Mat4 L = lie::inverse_se3(prev) * next;
    steps_[i] = L;
    if (i < n) link_from_joint_[i] = lie::inverse_se3(next) * link_frames_[i];
    prev = next;
  }
  lower_.resize(n);
  upper_.resize(n);
  for (int i = 0; i < n; ++i) {
    const bool rev = types_[i] == JointType::Revolute;
    lower_[i] = rev ? -M_PI : -std::numeric_limits<double>::infinity();
    upper_[i] = rev ? M_PI : std::numeric_limits<double>::infinity();
  }
  inertias_.assign(n, LinkInertia{});
  damping_ = Eigen::VectorXd::Zero(n);
  armature_ = Eigen::VectorXd::Zero(n);
}

Chain Chain::from_dh(const std::vector<DHRow>& rows, DHConvention convention, const Mat4& base_in,
                     const Mat4& tool_in) {
  const Mat4 base = checked_rigid(base_in, "base transform"), tool = checked_rigid(tool_in, "tool transform");
  const int n = static_cast<int>(rows.size());
  std::vector<Twist> screws(n);
  std::vector<JointType> types(n);
  std::vector<Mat4> links(n);
  Mat4 F = base;
  for (int i = 0; i < n; ++i) {
    const DHRow& r = rows[i];
    if (!(std::isfinite(r.a) && std::isfinite(r.alpha) && std::isfinite(r.d) && std::isfinite(r.theta_offset))) {
      throw std::invalid_argument("DH row " + std::to_string(i) + " contains NaN or infinity");
    }
    const Mat4 fixed_z = rot_z(r.theta_offset) * trans(0, 0, r.d);
    const Mat4 fixed_x = trans(r.a, 0, 0) * rot_x(r.alpha);
    Mat4 axis_frame;
    if (convention == DHConvention::Standard) {
      axis_frame = F;  // joint i moves about z_{i-1}
      F = F * fixed_z * fixed_x;
    } else {
      F = F * rot_x(r.alpha) * trans(r.a, 0, 0) * fixed_z;
      axis_frame = F;  // joint i moves about z_i
    }
    const Vec3 z = axis_frame.block<3, 1>(0, 2), o = axis_frame.block<3, 1>(0, 3);
    types[i] = r.type;
    if (r.type == JointType::Revolute) {
      screws[i] << z, -z.cross(o);
    } else {
      screws[i] << Vec3::Zero(), z;
    }
    links[i] = F;
  }
  return Chain(screws, F * tool, types, links);
}

Chain Chain::with_limits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) const {
  if (lower.size() != dof() || upper.size() != dof()) {
    throw std::invalid_argument("limits must have one entry per joint (" + std::to_string(dof()) + ")");
  }
  for (int i = 0; i < dof(); ++i) {
    if (std::isnan(lower[i]) || std::isnan(upper[i]) || lower[i] > upper[i] ||
        lower[i] == std::numeric_limits<double>::infinity() || upper[i] == -std::numeric_limits<double>::infinity()) {
      throw std::invalid_argument("joint " + std::to_string(i) +
                                  " limits must satisfy lower <= upper, lower < inf, upper > -inf (no NaN)");
    }
  }
  Chain c = *this;
  c.lower_ = lower;
  c.upper_ = upper;
  return c;
}

Chain Chain::with_inertias(const std::vector<LinkInertia>& inertias) const {
  if (static_cast<int>(inertias.size()) != dof()) {
    throw std::invalid_argument("need one link inertia per joint (" + std::to_string(dof()) + ")");
  }
  for (int i = 0; i < dof(); ++i) {
    const LinkInertia& li = inertias[i];
    const std::string name = "link " + std::to_string(i);
    if (!(std::isfinite(li.mass) && li.com.allFinite() && li.inertia.allFinite())) {
      throw std::invalid_argument(name + " inertia contains NaN or infinity");
    }
    if (li.mass < 0.0) throw std::invalid_argument(name + " has negative mass");
    if (li.mass == 0.0 && li.inertia.cwiseAbs().maxCoeff() > 0.0) {
      throw std::invalid_argument(name + " has zero mass but a non-zero rotational inertia");
    }
    const double scale = std::max(1.0, li.inertia.cwiseAbs().maxCoeff());
    if ((li.inertia - li.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
      throw std::invalid_argument(name + " rotational inertia is not symmetric");
    }
    const Vec3 m = Eigen::SelfAdjointEigenSolver<Mat3>(li.inertia).eigenvalues();
    if (m.minCoeff() < -1e-9 * scale || m[0] + m[1] < m[2] - 1e-9 * scale) {
      throw std::invalid_argument(name + " rotational inertia is not physical (needs principal moments >= 0 obeying the triangle inequality)");
    }
  }
  Chain c = *this;
  c.inertias_ = inertias;
  return c;
}

Chain Chain::with_joint_dynamics(const Eigen::VectorXd& damping, const Eigen::VectorXd& armature) const {
  auto check = [&](const Eigen::VectorXd& v, const char* what) {
    if (v.size() != dof())
      throw std::invalid_argument(std::string(what) + " needs " + std::to_string(dof()) + " entries, got " + std::to_string(v.size()));
    for (int i = 0; i < dof(); ++i)
      if (!(std::isfinite(v[i]) && v[i] >= 0.0))
        throw std::invalid_argument(std::string(what) + " of joint " + std::to_string(i) + " must be finite and >= 0");
  };
  check(damping, "damping");
  check(armature, "armature");
  Chain c = *this;
  c.damping_ = damping;
  c.armature_ = armature;
  return c;
}

Chain Chain::with_name(std::string name) const {
  Chain c = *this;
  c.name_ = std::move(name);
  return c;
}

void Chain::check_q(const Eigen::Ref<const Eigen::VectorXd>& v, const char* what) const {
  if (v.size() != dof()) {
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(v.size()) +
                                " entries, expected " + std::to_string(dof()));
  }
}

template <class Visit>
void Chain::walk(const double* c, const double* s, const double* q, Mat4& T, Visit&& visit) const {
  // 4 × 4 products (vectorised by Eigen) are twice as fast here as 3 × 3 ones and 3-vectors
  T.setIdentity();
  const int n = dof();
  for (int i = 0; i < n; ++i) {
    T = T * steps_[i];
    if (types_[i] == JointType::Revolute) {
      const Eigen::Vector4d x = T.col(0), y = T.col(1);
      T.col(0) = c[i] * x + s[i] * y;
      T.col(1) = c[i] * y - s[i] * x;
    } else {
      T.col(3) += q[i] * T.col(2);
    }
    visit(i, T);
  }
  T = T * steps_[n];
}

template <class Visit>
void Chain::walk(const Eigen::Ref<const Eigen::VectorXd>& q, Mat4& T, Visit&& visit) const {
  check_q(q, "q");
  double c[kMaxDof], s[kMaxDof];
  for (int i = 0; i < dof(); ++i) c[i] = std::cos(q[i]), s[i] = std::sin(q[i]);
  walk(c, s, q.data(), T, visit);
}

Mat4 Chain::fk(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  Mat4 T;
  walk(q, T, [](int, const Mat4&) {});
  return T;
}

void Chain::link_poses(const Eigen::Ref<const Eigen::VectorXd>& q, Mat4* out) const {
  Mat4 T;
  walk(q, T, [&](int i, const Mat4& Ti) { out[i] = Ti * link_from_joint_[i]; });
}

namespace {

// Column i of J_s: the joint frame's z axis and origin give [z; p × z] (revolute) or [0; z].
inline void jacobian_column(JointType t, const Mat4& T, Eigen::Ref<Twist> col) {
  const Vec3 z = T.block<3, 1>(0, 2);
  if (t == JointType::Revolute) {
    col << z, Vec3(T.block<3, 1>(0, 3)).cross(z);
  } else {
    col << Vec3::Zero(), z;
  }
}

}  // namespace

Jacobian Chain::jacobian_space(const Eigen::Ref<const Eigen::VectorXd>& q, Mat4& T_base_ee) const {
  Jacobian J(6, dof());
  walk(q, T_base_ee, [&](int i, const Mat4& Ti) { jacobian_column(types_[i], Ti, J.col(i)); });
  return J;
}

Jacobian Chain::jacobian_space(const Eigen::Ref<const Eigen::VectorXd>& q, Mat4& T_base_ee, Mat4* link_poses) const {
  Jacobian J(6, dof());
  walk(q, T_base_ee, [&](int i, const Mat4& Ti) {
    jacobian_column(types_[i], Ti, J.col(i));
    link_poses[i] = Ti * link_from_joint_[i];
  });
  return J;
}

Mat4 Chain::fk_cos_sin(const double* cos_q, const double* sin_q, Jacobian* J_space) const {
  for (const JointType t : types_)
    if (t != JointType::Revolute) throw std::invalid_argument("fk_cos_sin: every joint must be revolute");
  Mat4 T;
  if (J_space) {
    J_space->resize(6, dof());
    walk(cos_q, sin_q, nullptr, T, [&](int i, const Mat4& Ti) { jacobian_column(JointType::Revolute, Ti, J_space->col(i)); });
  } else {
    walk(cos_q, sin_q, nullptr, T, [](int, const Mat4&) {});
  }
  return T;
}

Jacobian Chain::jacobian_space(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  Mat4 T;
  return jacobian_space(q, T);
}

Jacobian Chain::jacobian_body(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  Mat4 T;
  Jacobian J = jacobian_space(q, T);
  const Mat3 Rt = T.topLeftCorner<3, 3>().transpose();
  const Vec3 p = T.topRightCorner<3, 1>();
  for (int i = 0; i < dof(); ++i) {  // Ad(T⁻¹) s = [Rᵀ ω; Rᵀ (v − p × ω)]
    const Vec3 w = J.col(i).head<3>(), v = J.col(i).tail<3>();
    J.col(i) << Rt * w, Rt * (v - p.cross(w));
  }
  return J;
}

Jacobian Chain::screw_rates(const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& qd) const {
  check_q(qd, "qd");
  const Jacobian S = jacobian_space(q);
  Jacobian Sd(6, dof());
  Twist V = Twist::Zero();  // Σ_{i<j} q̇_i S_i, so that Σ_{i<j} q̇_i [S_i, S_j] = [V, S_j]
  for (int j = 0; j < dof(); ++j) {
    Sd.col(j) = lie::bracket(V, S.col(j));
    V += qd[j] * S.col(j);
  }
  return Sd;
}

Vec3 Chain::point_velocity(const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& qd, const Vec3& p_ee) const {
  check_q(qd, "qd");
  Mat4 T;
  const Jacobian S = jacobian_space(q, T);
  const Vec3 x = T.topLeftCorner<3, 3>() * p_ee + T.topRightCorner<3, 1>();
  const Twist V = S * qd;
  return V.head<3>().cross(x) + V.tail<3>();
}

Vec3 Chain::point_acceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                               const Eigen::Ref<const Eigen::VectorXd>& qd,
                               const Eigen::Ref<const Eigen::VectorXd>& qdd, const Vec3& p_ee) const {
  check_q(qd, "qd");
  check_q(qdd, "qdd");
  Mat4 T;
  const Jacobian S = jacobian_space(q, T);
  const Vec3 x = T.topLeftCorner<3, 3>() * p_ee + T.topRightCorner<3, 1>();
  // Backward sweep: u = Σ_{j>i} q̇_j S_j x (a direction, so S_i acts on it as ω_i ×).
  Vec3 acc = Vec3::Zero(), u = Vec3::Zero();
  for (int i = dof() - 1; i >= 0; --i) {
    const Vec3 w = S.col(i).head<3>();
    const Vec3 a = w.cross(x) + S.col(i).tail<3>();  // S_i x
    acc += qdd[i] * a + qd[i] * qd[i] * w.cross(a) + 2.0 * qd[i] * w.cross(u);
    u += qd[i] * a;
  }
  return acc;
}

Twist jacobian_dot_times(const Jacobian& S, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  Twist V = Twist::Zero(), out = Twist::Zero();
  for (int k = 0; k < S.cols(); ++k) {
    const Twist s = S.col(k);
    out += qd[k] * lie::bracket(V, s);
    V += qd[k] * s;
  }
  return out;
}

}  // namespace screwkit
