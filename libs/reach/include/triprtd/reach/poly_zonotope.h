#pragma once
/// Polynomial zonotopes (Kochdumper & Althoff, "Sparse polynomial zonotopes", 2021) on Eigen:
///   PZ = { c + Σ_i G(:,i) Π_k α_k^E(k,i) + Σ_j GI(:,j) β_j  |  α, β ∈ [−1, 1] }
/// with exponent tracking: row k of E belongs to the factor with global id ids[k], so two sets
/// that share a factor id share its value — sums and products stay exact where the factor is
/// the same (here: the human and prosthesis trajectory parameters κ_h, κ_p). The columns of GI
/// are independent factors, each used once (a fresh factor per column).
///
/// Every operation returns an enclosure of the exact result; nothing is ever dropped — a
/// generator that must go is boxed into independent generators (which are fresh factors).
///
/// Storage is bounded: Eigen matrices with a compile-time capacity and boost's static_vector,
/// so no operation here touches the heap and the online composition runs on the caller's stack
/// (the per-thread scratch; the immutable context is the reach table, heel_strike_set.h). The
/// capacities hold every intermediate set of the heel-strike composition for ComposeSettings in
/// their supported range; an operation whose result would not fit throws ContractViolation
/// naming the capacity. Assigning a larger matrix to a member directly is a contract violation
/// that only Eigen's debug assertions catch.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <boost/container/static_vector.hpp>

namespace triprtd::reach {

using FactorId = std::int32_t;

inline constexpr int kMaxDim = 4;            ///< set dimension (2×2 rotation sets, column-major)
inline constexpr int kMaxFactors = 8;        ///< dependent factor ids of one set
inline constexpr int kMaxDependent = 64;     ///< dependent generators (distinct monomials)
inline constexpr int kMaxIndependent = 192;  ///< independent generators
inline constexpr int kMaxZonotopeGenerators = kMaxDependent + kMaxIndependent;

using SetVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDim, 1>;
using DependentGenerators =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDim, kMaxDependent>;
using ExponentMatrix =
    Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxFactors, kMaxDependent>;
using IndependentGenerators = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                            kMaxDim, kMaxIndependent>;
using ZonotopeGenerators = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                         kMaxDim, kMaxZonotopeGenerators>;
/// A linear map between set dimensions (at most kMaxDim × kMaxDim).
using SetMap =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDim, kMaxDim>;
using FactorIds = boost::container::static_vector<FactorId, kMaxFactors>;

/// A fresh, process-wide unique factor id (thread-safe), for independent dependent factors.
FactorId NewFactorId();

struct PolyZonotope {
  SetVector c;               ///< centre, n
  DependentGenerators g;     ///< dependent generators, n × h
  ExponentMatrix e;          ///< exponents, p × h (p = ids.size())
  FactorIds ids;             ///< factor ids of the rows of e, strictly increasing
  IndependentGenerators gi;  ///< independent generators, n × q

  int dim() const { return static_cast<int>(c.size()); }
  int dependent() const { return static_cast<int>(g.cols()); }
  int independent() const { return static_cast<int>(gi.cols()); }

  /// The point {c}.
  static PolyZonotope Point(const SetVector& c);
  /// c + g·α_id (one linear factor).
  static PolyZonotope Linear(const SetVector& c, const SetVector& g, FactorId id);

  /// Throws ContractViolation if the shapes disagree, ids are not strictly increasing, an
  /// exponent is negative, or a value is not finite.
  void Validate() const;

  /// The value at given dependent factor values (`values[k]` for ids[k]) and independent
  /// factor values `beta` (size q; empty = all zero).
  Eigen::VectorXd Evaluate(const Eigen::VectorXd& values, const Eigen::VectorXd& beta = {}) const;
};

/// Merges columns with equal exponents, moves the all-zero-exponent column into c and
/// removes exactly-zero generators and unused factor rows. Same set.
PolyZonotope Compact(PolyZonotope z);

/// {a(α) + b(α)}: factors with the same id take the same value (dependency-preserving).
PolyZonotope ExactPlus(const PolyZonotope& a, const PolyZonotope& b);
/// {x + y | x ∈ a, y ∈ b} with a and b independent: b's factors are renamed fresh first.
PolyZonotope MinkowskiSum(const PolyZonotope& a, const PolyZonotope& b);
/// {M x}. Throws ContractViolation unless M is at most kMaxDim × kMaxDim.
PolyZonotope LinearMap(const SetMap& m, const PolyZonotope& z);
template <typename Derived>
PolyZonotope LinearMap(const Eigen::MatrixBase<Derived>& m, const PolyZonotope& z);
/// ⊇ {M x | M ∈ [lo, hi], x ∈ z}: mid·z ⊕ rad·|z| (the magnitude bound of z boxed).
PolyZonotope IntervalMap(const Eigen::MatrixXd& lo, const Eigen::MatrixXd& hi,
                         const PolyZonotope& z);

/// A matrix polynomial zonotope: C + Σ_i G_i α^E_i + Σ_j GI_j β_j with matrix coefficients,
/// stored column-major as a PolyZonotope of dimension rows·cols.
struct MatPolyZonotope {
  int rows = 0, cols = 0;
  PolyZonotope z;
};
/// The exact rotation set {R(φ) : (cos φ, sin φ) ∈ u} for a 2-D set u of (cos, sin): the
/// entries of R are linear in (cos φ, sin φ), so this is exact.
MatPolyZonotope RotationOf(const PolyZonotope& u);

/// ⊇ {M(α, β) x(α, β')}: products of dependent terms are exact (exponents add for shared ids);
/// every product involving an independent generator becomes a new independent generator.
PolyZonotope Multiply(const MatPolyZonotope& m, const PolyZonotope& x);
/// ⊇ {s(α)·x(α)} for a 1-D s (scalar times vector), with the same rules.
PolyZonotope ScalarTimes(const PolyZonotope& s, const PolyZonotope& x);

/// Bounds of a monomial Π α_k^E_k over [−1, 1]: [0, 1] if every exponent is even, else [−1, 1].
bool AllEven(const ExponentMatrix& e, int column);

/// Keeps at most `max_independent` independent generators (the largest by 2-norm; the rest are
/// boxed into n new ones, so max_independent ≥ n) and boxes every dependent generator whose
/// monomial involves a factor outside `keep` when more than `max_dependent` dependent
/// generators remain (smallest first). Monomials only in `keep` are never touched.
PolyZonotope Reduce(const PolyZonotope& z, const FactorIds& keep, int max_dependent,
                    int max_independent);

/// The zonotope c + G β ⊇ z (all factors treated as independent; even monomials by the
/// [0, 1] rule: centre g/2, generator g/2).
struct Zonotope {
  SetVector c;
  ZonotopeGenerators g;
};
Zonotope ToZonotope(const PolyZonotope& z);
/// The interval hull [lo, hi] ⊇ z.
void IntervalHull(const PolyZonotope& z, Eigen::VectorXd* lo, Eigen::VectorXd* hi);

/// Substitutes α_id = value (value ∈ [−1, 1]): the subset where that factor is fixed.
PolyZonotope SliceAtPoint(const PolyZonotope& z, FactorId id, double value);
/// Restricts α_id to [lo, hi] ⊆ [−1, 1] and renormalises it onto [−1, 1] under the same id:
/// α = m + r α' with the binomial expansion of every power (exact).
PolyZonotope SliceOnInterval(const PolyZonotope& z, FactorId id, double lo, double hi);

/// For a z whose dependent part involves only factor `id` (and no independent generators):
/// its value and derivative d/dα at α_id = value.
SetVector EvaluateIn(const PolyZonotope& z, FactorId id, double value,
                     SetVector* derivative = nullptr);

/// z = poly(α_id) ⊕ buffer: poly holds c and the monomials in `id` alone; every other term
/// (other factors, mixed terms, independent generators) goes into the zonotope buffer, which
/// therefore does not depend on α_id (the paper's eq. 14).
struct SplitResult {
  PolyZonotope poly;
  Zonotope buffer;
};
SplitResult SplitOnFactor(const PolyZonotope& z, FactorId id);

/// The vertices of a 2-D zonotope, counter-clockwise (for drawing).
std::vector<Eigen::Vector2d> Vertices2d(const Zonotope& z);

/// Whether a 2-D point lies in a 2-D zonotope (exact up to `tolerance`, by its polygon).
bool Contains2d(const Zonotope& z, const Eigen::Vector2d& point, double tolerance = 1e-12);

namespace internal {
/// Throws ContractViolation unless a rows × cols map fits in a SetMap.
void CheckMapShape(Eigen::Index rows, Eigen::Index cols, const char* what);
}  // namespace internal

template <typename Derived>
PolyZonotope LinearMap(const Eigen::MatrixBase<Derived>& m, const PolyZonotope& z) {
  internal::CheckMapShape(m.rows(), m.cols(), "LinearMap");
  return LinearMap(SetMap(m), z);
}

}  // namespace triprtd::reach
