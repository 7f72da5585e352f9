#include "triprtd/reach/heel_strike_set.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "triprtd/common/check.h"

namespace triprtd::reach {
namespace {

// Floating-point slack added to every analytic remainder bound [same units].
constexpr double kRoundingSlack = 1e-12;

Eigen::Matrix2d Rotation(double angle) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}

// Complex product of two (cos, sin) sets: the rotation by the sum of their angles.
PolyZonotope Compose(const PolyZonotope& a, const PolyZonotope& b, const ComposeSettings& s) {
  return Reduce(Multiply(RotationOf(a), b), {kHumanFactor, kProsthesisFactor}, s.max_dependent,
                s.max_independent);
}

}  // namespace

Result<void> Subinterval::Check(const char* what) const {
  if (!std::isfinite(lo) || !std::isfinite(hi))
    return Fail(std::string(what) + ": non-finite bound");
  if (lo > hi) {
    return Fail(std::string(what) + ": inverted interval [" + std::to_string(lo) + ", " +
                std::to_string(hi) + "]");
  }
  if (lo < 0.0 || hi > 1.0) {
    return Fail(std::string(what) + ": [" + std::to_string(lo) + ", " + std::to_string(hi) +
                "] is not inside [0, 1]");
  }
  return {};
}

void ComposeSettings::Validate() const {
  TRIPRTD_THROW_UNLESS(max_dependent >= 0 && max_dependent <= kMaxDependent,
                       "ComposeSettings: max_dependent " << max_dependent << " outside [0, "
                                                         << kMaxDependent << "]");
  TRIPRTD_THROW_UNLESS(max_independent >= 2 && max_independent <= kMaxComposeIndependent,
                       "ComposeSettings: max_independent " << max_independent << " outside [2, "
                                                           << kMaxComposeIndependent << "]");
}

Subinterval UniformSubinterval(int i, int n) {
  TRIPRTD_THROW_UNLESS(n >= 1 && i >= 0 && i < n, "UniformSubinterval: index " << i << " of " << n);
  return {static_cast<double>(i) / n, static_cast<double>(i + 1) / n};
}

JointSet JointHeelStrikeSet(const stumble::JointVelocityFit& fit, const Subinterval& k,
                            FactorId id) {
  if (Result<void> ok = k.Check("JointHeelStrikeSet: subinterval"); !ok) {
    throw ContractViolation(ok.error().message);
  }
  const std::array<double, 2> pq = fit.PositionAffine(1.0);  // q̃(1; k) = P + k Q
  const double a = pq[0] + k.mid() * pq[1], b = k.radius() * pq[1];
  const double ca = std::cos(a), sa = std::sin(a);
  JointSet out;
  PolyZonotope& u = out.rotation;
  u.c = Eigen::Vector2d(ca, sa);
  u.g.resize(2, 2);
  u.g.col(0) << -b * sa, b * ca;
  u.g.col(1) << -0.5 * b * b * ca, -0.5 * b * b * sa;
  u.e.resize(1, 2);
  u.e << 1, 2;
  u.ids = {id};
  const double remainder = std::abs(b * b * b) / 6.0 + kRoundingSlack;
  u.gi = remainder * Eigen::Matrix2d::Identity();
  u = Compact(u);
  // dq̃/dτ at τ = 1 is affine in k: v(k) = v(0) + (v(1) − v(0)) k.
  const double v0 = fit.Velocity(1.0, 0.0), v1 = fit.Velocity(1.0, 1.0) - v0;
  out.rate = Compact(PolyZonotope::Linear(Eigen::VectorXd::Constant(1, v0 + v1 * k.mid()),
                                          Eigen::VectorXd::Constant(1, v1 * k.radius()), id));
  return out;
}

std::array<JointSet, biped::kNq> JointSetsFor(const stumble::StepLengthFit& fit,
                                              const Subinterval& k_h, const Subinterval& k_p) {
  std::array<JointSet, biped::kNq> out;
  for (int j = 0; j < biped::kNq; ++j) {
    const bool prosthesis = j == biped::kStanceKnee;
    out[j] = JointHeelStrikeSet(fit.joints[j], prosthesis ? k_p : k_h,
                                prosthesis ? kProsthesisFactor : kHumanFactor);
  }
  return out;
}

HeelStrikeSet ComposeHeelStrikeSet(const biped::BipedModel& model,
                                   const std::array<JointSet, biped::kNq>& joints,
                                   const biped::Vec5& q0, const Subinterval& k_h,
                                   const Subinterval& k_p, const ComposeSettings& settings) {
  ThrowUnlessFinite(q0, "ComposeHeelStrikeSet: q0", biped::kCoordinateNames.data());
  settings.Validate();
  for (const auto& [interval, name] : {std::pair{k_h, "K_h"}, std::pair{k_p, "K_p"}}) {
    if (Result<void> ok = interval.Check(name); !ok) throw ContractViolation(ok.error().message);
  }
  using biped::Link;
  using biped::Point;
  // Joint rotations by q0 (exact), then link rotations along the chain.
  std::array<PolyZonotope, biped::kNq> u;
  for (int j = 0; j < biped::kNq; ++j) u[j] = LinearMap(Rotation(q0[j]), joints[j].rotation);
  std::array<PolyZonotope, biped::kNumLinks> link;
  link[static_cast<int>(Link::kTorso)] = u[biped::kTorso];
  link[static_cast<int>(Link::kStanceFemur)] =
      Compose(u[biped::kTorso], u[biped::kStanceHip], settings);
  link[static_cast<int>(Link::kStanceTibia)] =
      Compose(link[static_cast<int>(Link::kStanceFemur)], u[biped::kStanceKnee], settings);
  link[static_cast<int>(Link::kSwingFemur)] =
      Compose(u[biped::kTorso], u[biped::kSwingHip], settings);
  link[static_cast<int>(Link::kSwingTibia)] =
      Compose(link[static_cast<int>(Link::kSwingFemur)], u[biped::kSwingKnee], settings);

  const bool pis = true;  // the stumble happens with the prosthesis in stance
  const Eigen::Matrix<double, 1, 5> c_sw = model.PointCoefficients(Point::kSwingFoot, pis);
  const Eigen::Matrix<double, 1, 5> c_com = model.PointCoefficients(Point::kCom, pis);
  const biped::Mat5& a = biped::BipedModel::LinkAngleMap();

  PolyZonotope x = PolyZonotope::Point(Eigen::VectorXd::Zero(1));
  PolyZonotope y = PolyZonotope::Point(Eigen::VectorXd::Zero(1));
  for (int j = 0; j < biped::kNumLinks; ++j) {
    // e(φ) = (sin φ, −cos φ): x picks sin φ_j = u_j,y; de_x/dφ = cos φ_j = u_j,x.
    Eigen::RowVector2d pick_sin(0.0, c_sw[j] - c_com[j]), pick_cos(c_com[j], 0.0);
    x = ExactPlus(x, LinearMap(pick_sin, link[j]));
    PolyZonotope rate = PolyZonotope::Point(Eigen::VectorXd::Zero(1));
    for (int l = 0; l < biped::kNq; ++l) {
      if (a(j, l) != 0.0)
        rate = ExactPlus(rate, LinearMap(Eigen::MatrixXd::Constant(1, 1, a(j, l)), joints[l].rate));
    }
    y = ExactPlus(y, ScalarTimes(rate, LinearMap(pick_cos, link[j])));
  }
  const FactorIds factors = {kHumanFactor, kProsthesisFactor};
  x = Reduce(x, factors, settings.max_dependent, settings.max_independent);
  y = Reduce(y, factors, settings.max_dependent, settings.max_independent);
  HeelStrikeSet out;
  out.k_h = k_h;
  out.k_p = k_p;
  out.xr = Reduce(
      ExactPlus(LinearMap(Eigen::Vector2d(1.0, 0.0), x), LinearMap(Eigen::Vector2d(0.0, 1.0), y)),
      factors, settings.max_dependent, settings.max_independent);
  const SplitResult split = SplitOnFactor(out.xr, kProsthesisFactor);
  out.poly = split.poly;
  out.buffer = split.buffer;
  return out;
}

Eigen::Vector2d HeelStrikeSet::PolyAt(double k_p_value, Eigen::Vector2d* gradient) const {
  TRIPRTD_THROW_UNLESS(
      std::isfinite(k_p_value) && k_p_value >= k_p.lo - 1e-12 && k_p_value <= k_p.hi + 1e-12,
      "PolyAt: k_p " << k_p_value << " outside [" << k_p.lo << ", " << k_p.hi << "]");
  SetVector d;
  const double kappa = std::clamp(k_p.Factor(k_p_value), -1.0, 1.0);
  const SetVector v = EvaluateIn(poly, kProsthesisFactor, kappa, &d);
  if (gradient)
    *gradient = k_p.radius() > 0 ? Eigen::Vector2d(d / k_p.radius()) : Eigen::Vector2d::Zero();
  return v;
}

ReachTable BuildReachTable(const std::vector<stumble::StepLengthFit>& fits, int subintervals) {
  TRIPRTD_THROW_UNLESS(subintervals >= 1, "BuildReachTable: subintervals must be >= 1");
  ReachTable table;
  table.subintervals = subintervals;
  for (const stumble::StepLengthFit& fit : fits) {
    std::array<std::vector<JointSet>, biped::kNq> joints;
    for (int j = 0; j < biped::kNq; ++j) {
      const FactorId id = j == biped::kStanceKnee ? kProsthesisFactor : kHumanFactor;
      for (int i = 0; i < subintervals; ++i) {
        joints[j].push_back(
            JointHeelStrikeSet(fit.joints[j], UniformSubinterval(i, subintervals), id));
      }
    }
    table.step_lengths.push_back(fit.step_length);
    table.sets.push_back(std::move(joints));
  }
  return table;
}

HeelStrikeReach::HeelStrikeReach(const biped::BipedModel& model,
                                 const std::vector<stumble::StepLengthFit>& fits, int subintervals,
                                 ComposeSettings settings)
    : HeelStrikeReach(model, fits, BuildReachTable(fits, subintervals), settings) {}

HeelStrikeReach::HeelStrikeReach(const biped::BipedModel& model,
                                 std::vector<stumble::StepLengthFit> fits, ReachTable table,
                                 ComposeSettings settings)
    : model_(model), fits_(std::move(fits)), settings_(settings), table_(std::move(table)) {
  settings_.Validate();
  TRIPRTD_THROW_UNLESS(table_.sets.size() == fits_.size(),
                       "HeelStrikeReach: the table has "
                           << table_.sets.size() << " step lengths, the fits " << fits_.size());
  for (size_t s = 0; s < fits_.size(); ++s) {
    TRIPRTD_THROW_UNLESS(std::abs(table_.step_lengths[s] - fits_[s].step_length) < 1e-9,
                         "HeelStrikeReach: step length "
                             << s << " is " << table_.step_lengths[s] << " m in the table, "
                             << fits_[s].step_length << " m in the fits");
  }
}

Result<void> HeelStrikeReach::CheckOnset(int step_length_index, const biped::Vec5& q0) const {
  if (step_length_index < 0 || step_length_index >= step_lengths()) {
    return Fail("unknown step-length index " + std::to_string(step_length_index) + " (have " +
                std::to_string(step_lengths()) + ")");
  }
  if (!q0.allFinite()) return Fail("q0 is not finite");
  const biped::Vec5 off = (q0 - fits_[step_length_index].onset_state.q).cwiseAbs();
  int worst = 0;
  off.maxCoeff(&worst);
  if (off[worst] <= kOnsetAngleTolerance) return {};
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  char text[200];
  std::snprintf(text, sizeof text,
                "q0 outside the onset region: %s is %.2f deg from the step length's onset (the "
                "reachable sets hold within %.1f deg)",
                biped::kCoordinateNames[worst], off[worst] * kDeg, kOnsetAngleTolerance * kDeg);
  return Fail(text);
}

Result<HeelStrikeSet> HeelStrikeReach::Compose(int step_length_index, const biped::Vec5& q0,
                                               const Subinterval& k_h,
                                               const Subinterval& k_p) const {
  if (step_length_index < 0 || step_length_index >= step_lengths()) {
    return Fail("unknown step-length index " + std::to_string(step_length_index) + " (have " +
                std::to_string(step_lengths()) + ")");
  }
  if (Result<void> ok = k_h.Check("K_h"); !ok) return std::unexpected(ok.error());
  if (Result<void> ok = k_p.Check("K_p"); !ok) return std::unexpected(ok.error());
  for (int j = 0; j < biped::kNq; ++j) {
    if (!std::isfinite(q0[j]))
      return Fail(std::string("q0.") + biped::kCoordinateNames[j] + " is not finite");
  }
  auto grid_index = [this](const Subinterval& k) {
    const int n = table_.subintervals;
    const int i = static_cast<int>(std::lround(k.lo * n));
    const Subinterval u = UniformSubinterval(std::clamp(i, 0, n - 1), n);
    return std::abs(u.lo - k.lo) < 1e-12 && std::abs(u.hi - k.hi) < 1e-12 ? i : -1;
  };
  const int ih = grid_index(k_h), ip = grid_index(k_p);
  std::array<JointSet, biped::kNq> joints;
  const stumble::StepLengthFit& fit = fits_[step_length_index];
  for (int j = 0; j < biped::kNq; ++j) {
    const bool prosthesis = j == biped::kStanceKnee;
    const int i = prosthesis ? ip : ih;
    joints[j] = i >= 0 ? table_.sets[step_length_index][j][i]
                       : JointHeelStrikeSet(fit.joints[j], prosthesis ? k_p : k_h,
                                            prosthesis ? kProsthesisFactor : kHumanFactor);
  }
  return ComposeHeelStrikeSet(model_, joints, q0, k_h, k_p, settings_);
}

ContainmentCheck CheckContainment(const HeelStrikeSet& set, double k_h, double k_p,
                                  const Eigen::Vector2d& point) {
  ContainmentCheck out;
  Eigen::VectorXd values(static_cast<Eigen::Index>(set.xr.ids.size()));
  for (size_t k = 0; k < set.xr.ids.size(); ++k) {
    values[static_cast<Eigen::Index>(k)] =
        set.xr.ids[k] == kHumanFactor ? set.k_h.Factor(k_h) : set.k_p.Factor(k_p);
  }
  const Eigen::VectorXd dependent = set.xr.Evaluate(values);
  Zonotope remainder{Eigen::Vector2d::Zero(), set.xr.gi};
  out.in_xr = Contains2d(remainder, point - dependent);
  const SetVector poly = EvaluateIn(set.poly, kProsthesisFactor, set.k_p.Factor(k_p));
  Zonotope shifted{poly + set.buffer.c, set.buffer.g};
  out.in_split = Contains2d(shifted, point);
  return out;
}

}  // namespace triprtd::reach
