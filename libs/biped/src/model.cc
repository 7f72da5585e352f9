#include "triprtd/biped/model.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "spd_solve_internal.h"
#include "triprtd/common/check.h"

namespace triprtd::biped {
namespace {

using internal::Combine;
using LinkTrig = internal::LinkTrig<double>;

}  // namespace

Point LinkCom(Link link) {
  switch (link) {
    case Link::kTorso: return Point::kTorsoCom;
    case Link::kStanceFemur: return Point::kStanceFemurCom;
    case Link::kStanceTibia: return Point::kStanceTibiaCom;
    case Link::kSwingFemur: return Point::kSwingFemurCom;
    case Link::kSwingTibia: return Point::kSwingTibiaCom;
  }
  throw ContractViolation("LinkCom: unknown link");
}

const Mat5& BipedModel::LinkAngleMap() {
  // Rows: torso, stance femur, stance tibia, swing femur, swing tibia.
  // Columns: q_h1, q_h2, q_h3, q_h4, q_p1.
  static const Mat5 a = [] {
    Mat5 m;
    m << 1, 0, 0, 0, 0,  //
        1, 1, 0, 0, 0,   //
        1, 1, 0, 0, 1,   //
        1, 0, 1, 0, 0,   //
        1, 0, 1, 1, 0;
    return m;
  }();
  return a;
}

Vec5 BipedModel::LinkAngles(const Vec5& q) { return LinkAnglesT<double>(q); }

const Mat5& BipedModel::InverseLinkAngleMap() {
  // A is unimodular; its inverse recovers relative angles as differences of link angles:
  // q_h1 = φ_T, q_h2 = φ_sf − φ_T, q_h3 = φ_wf − φ_T, q_h4 = φ_wt − φ_wf, q_p1 = φ_st − φ_sf.
  static const Mat5 a_inv = [] {
    Mat5 m;
    m << 1, 0, 0, 0, 0,  //
        -1, 1, 0, 0, 0,  //
        -1, 0, 0, 1, 0,  //
        0, 0, 0, -1, 1,  //
        0, -1, 1, 0, 0;
    return m;
  }();
  return a_inv;
}

BipedModel::BipedModel(BipedParams params) : params_(std::move(params)) {
  if (Result<void> valid = params_.Validate(); !valid) {
    throw ContractViolation("BipedModel: invalid parameters '" + params_.name +
                            "': " + valid.error().message);
  }
  const double lf = params_.femur.length;
  const double lt = params_.tibia.length;
  for (int flag = 0; flag < 2; ++flag) {
    const bool pis = flag == 1;
    const LinkParams& stance_tibia = pis ? params_.prosthetic_tibia : params_.tibia;
    const LinkParams& swing_tibia = pis ? params_.tibia : params_.prosthetic_tibia;
    auto& c = coefficients_[flag];
    auto set = [&](Point p, double torso, double sf, double st, double wf, double wt) {
      c[static_cast<int>(p)] << torso, sf, st, wf, wt;
    };
    // The torso points up: its proximal→distal direction is −e(φ_torso).
    set(Point::kStanceFoot, 0, 0, 0, 0, 0);
    set(Point::kStanceKnee, 0, 0, -lt, 0, 0);
    set(Point::kHip, 0, -lf, -lt, 0, 0);
    set(Point::kHead, -params_.torso.length, -lf, -lt, 0, 0);
    set(Point::kSwingKnee, 0, -lf, -lt, lf, 0);
    set(Point::kSwingFoot, 0, -lf, -lt, lf, lt);
    set(Point::kTorsoCom, -params_.torso.com, -lf, -lt, 0, 0);
    set(Point::kStanceFemurCom, 0, -lf + params_.femur.com, -lt, 0, 0);
    set(Point::kStanceTibiaCom, 0, 0, -lt + stance_tibia.com, 0, 0);
    set(Point::kSwingFemurCom, 0, -lf, -lt, params_.femur.com, 0);
    set(Point::kSwingTibiaCom, 0, -lf, -lt, lf, swing_tibia.com);

    link_masses_[flag] << params_.torso.mass, params_.femur.mass, stance_tibia.mass,
        params_.femur.mass, swing_tibia.mass;
    link_inertias_[flag] << params_.torso.inertia, params_.femur.inertia, stance_tibia.inertia,
        params_.femur.inertia, swing_tibia.inertia;

    mass_coupling_[flag].setZero();
    mass_moment_[flag].setZero();
    Coefficients com = Coefficients::Zero();
    const double total = link_masses_[flag].sum();
    for (int l = 0; l < kNumLinks; ++l) {
      const Coefficients& ci = c[static_cast<int>(LinkCom(static_cast<Link>(l)))];
      const double m = link_masses_[flag][l];
      mass_coupling_[flag] += m * ci.transpose() * ci;
      mass_moment_[flag] += m * ci.transpose();
      com += (m / total) * ci;
    }
    c[static_cast<int>(Point::kCom)] = com;
    total_mass_ = total;  // identical for both flags
  }
}

double BipedModel::link_mass(Link link, bool prosthesis_in_stance) const {
  return link_masses_[prosthesis_in_stance ? 1 : 0][static_cast<int>(link)];
}

double BipedModel::link_inertia(Link link, bool prosthesis_in_stance) const {
  return link_inertias_[prosthesis_in_stance ? 1 : 0][static_cast<int>(link)];
}

Vec2 BipedModel::Position(Point point, const Vec5& q, bool prosthesis_in_stance) const {
  return PositionT<double>(point, q, prosthesis_in_stance);
}

std::array<Vec2, kNumPoints> BipedModel::AllPositions(const Vec5& q,
                                                      bool prosthesis_in_stance) const {
  const LinkTrig t(q);
  std::array<Vec2, kNumPoints> out;
  for (int p = 0; p < kNumPoints; ++p) {
    out[p] = Combine<double>(coefficients(static_cast<Point>(p), prosthesis_in_stance), t.s, -t.c);
  }
  return out;
}

Mat2x5 BipedModel::Jacobian(Point point, const Vec5& q, bool prosthesis_in_stance) const {
  return JacobianT<double>(point, q, prosthesis_in_stance);
}

Vec2 BipedModel::JacobianDotTimesVelocity(Point point, const Vec5& q, const Vec5& qd,
                                          bool prosthesis_in_stance) const {
  return JacobianDotTimesVelocityT<double>(point, q, qd, prosthesis_in_stance);
}

DynamicsTerms BipedModel::Dynamics(const Vec5& q, const Vec5& qd, bool prosthesis_in_stance) const {
  return DynamicsT<double>(q, qd, prosthesis_in_stance);
}

Mat5 BipedModel::MassMatrix(const Vec5& q, bool prosthesis_in_stance) const {
  return Dynamics(q, Vec5::Zero(), prosthesis_in_stance).mass_matrix;
}

Vec5 BipedModel::CoriolisTimesVelocity(const Vec5& q, const Vec5& qd,
                                       bool prosthesis_in_stance) const {
  return Dynamics(q, qd, prosthesis_in_stance).coriolis;
}

Vec5 BipedModel::Gravity(const Vec5& q, bool prosthesis_in_stance) const {
  return Dynamics(q, Vec5::Zero(), prosthesis_in_stance).gravity;
}

Eigen::Matrix<double, 5, 4> BipedModel::InputMatrix() {
  Eigen::Matrix<double, 5, 4> b = Eigen::Matrix<double, 5, 4>::Zero();
  b.bottomRows<4>().setIdentity();
  return b;
}

Vec5 BipedModel::ForwardDynamics(const Vec5& q, const Vec5& qd, const Torques& u,
                                 bool prosthesis_in_stance) const {
  // Solve in link-angle space: with M = Aᵀ H A, C q̇ = Aᵀ c_φ, G = Aᵀ g_φ,
  //   q̈ = A⁻¹ H⁻¹ (A⁻ᵀ B u − c_φ − g_φ),
  // which avoids forming M (two 5×5×5 products) on the simulator's hot path.
  const LinkSpaceTerms<double> link = LinkSpaceDynamicsT<double>(q, qd, prosthesis_in_stance);
  // A⁻ᵀ B u: the torque each joint applies to the link below it, with the reaction on the
  // link above (u = stance hip, swing hip, swing knee, stance knee).
  Vec5 link_torque;
  link_torque[0] = -u[0] - u[1];  // torso: reaction of both hips
  link_torque[1] = u[0] - u[3];   // stance femur
  link_torque[2] = u[3];          // stance tibia
  link_torque[3] = u[1] - u[2];   // swing femur
  link_torque[4] = u[2];          // swing tibia
  const Vec5 rhs = link_torque - link.coriolis - link.gravity;
  Vec5 a;                                        // link angular accelerations φ̈
  internal::SolveSpd<5>(link.inertia, rhs, &a);  // NaN out if H is not SPD (NaN input)
  // q̈ = A⁻¹ φ̈: relative accelerations are differences of link accelerations.
  Vec5 qdd;
  qdd[kTorso] = a[0];
  qdd[kStanceHip] = a[1] - a[0];
  qdd[kSwingHip] = a[3] - a[0];
  qdd[kSwingKnee] = a[4] - a[3];
  qdd[kStanceKnee] = a[2] - a[1];
  return qdd;
}

Vec5 BipedModel::InverseDynamics(const Vec5& q, const Vec5& qd, const Vec5& qdd,
                                 bool prosthesis_in_stance) const {
  const DynamicsTerms d = Dynamics(q, qd, prosthesis_in_stance);
  return d.mass_matrix * qdd + d.coriolis + d.gravity;
}

Vec2 BipedModel::StanceGroundReaction(const Vec5& q, const Vec5& qd, const Vec5& qdd,
                                      bool prosthesis_in_stance) const {
  const Vec2 a_com = Jacobian(Point::kCom, q, prosthesis_in_stance) * qdd +
                     JacobianDotTimesVelocity(Point::kCom, q, qd, prosthesis_in_stance);
  return total_mass_ * (a_com + Vec2(0.0, params_.gravity));
}

BipedModel::SupportCheck BipedModel::EvaluateSupport(const Vec5& q, const Vec5& qd, const Vec5& qdd,
                                                     bool prosthesis_in_stance) const {
  const LinkTrig t(q);
  const Vec5 w = LinkAngles(qd);
  const Vec5 wd = LinkAngles(qdd);
  const Coefficients& com = coefficients(Point::kCom, prosthesis_in_stance);
  // a_com = Σ_j c_j (e'(φ_j) φ̈_j − e(φ_j) φ̇_j²), e = (sin, −cos), e' = (cos, sin).
  const Vec5 tangential = com.transpose().cwiseProduct(wd);
  const Vec5 centripetal = com.transpose().cwiseProduct(w.cwiseAbs2());
  const Vec2 a_com(tangential.dot(t.c) - centripetal.dot(t.s),
                   tangential.dot(t.s) + centripetal.dot(t.c));
  SupportCheck out;
  out.hip = Combine<double>(coefficients(Point::kHip, prosthesis_in_stance), t.s, -t.c);
  out.swing_foot =
      Combine<double>(coefficients(Point::kSwingFoot, prosthesis_in_stance), t.s, -t.c);
  out.ground_reaction = total_mass_ * (a_com + Vec2(0.0, params_.gravity));
  return out;
}

double BipedModel::KineticEnergy(const Vec5& q, const Vec5& qd, bool prosthesis_in_stance) const {
  return 0.5 * qd.dot(MassMatrix(q, prosthesis_in_stance) * qd);
}

double BipedModel::PotentialEnergy(const Vec5& q, bool prosthesis_in_stance) const {
  return total_mass_ * params_.gravity * Position(Point::kCom, q, prosthesis_in_stance).y();
}

double BipedModel::TotalEnergy(const BipedState& x) const {
  return KineticEnergy(x.q, x.qd, x.prosthesis_in_stance) +
         PotentialEnergy(x.q, x.prosthesis_in_stance);
}

Vec5 FromTextbookConfiguration(const Vec5& book) {
  // Book order (stance hip, swing hip, stance knee, swing knee, torso); its hip angles are
  // measured from the torso axis, so a straight-down femur reads π there and 0 here.
  Vec5 q;
  q[kTorso] = book[4];
  q[kStanceHip] = book[0] - M_PI;
  q[kSwingHip] = book[1] - M_PI;
  q[kSwingKnee] = book[3];
  q[kStanceKnee] = book[2];
  return q;
}

}  // namespace triprtd::biped
