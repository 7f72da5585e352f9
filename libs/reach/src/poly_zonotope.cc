#include "triprtd/reach/poly_zonotope.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <numeric>

#include "triprtd/common/check.h"

namespace triprtd::reach {
namespace {

// Factor ids below this are reserved for named factors (κ_h, κ_p); fresh ones start here.
constexpr FactorId kFirstFreshId = 1000;

void CheckCapacity(int count, int capacity, const char* what, const char* operation) {
  TRIPRTD_THROW_UNLESS(count <= capacity, operation << ": " << count << " " << what
                                                    << " exceed the capacity " << capacity
                                                    << " (poly_zonotope.h)");
}

FactorIds UnionIds(const FactorIds& a, const FactorIds& b) {
  std::array<FactorId, static_cast<std::size_t>(2) * kMaxFactors> merged{};
  const auto last = std::set_union(a.begin(), a.end(), b.begin(), b.end(), merged.begin());
  const int count = static_cast<int>(last - merged.begin());
  CheckCapacity(count, kMaxFactors, "factors", "UnionIds");
  return FactorIds(merged.begin(), last);
}

// The exponent matrix of `z` with its rows placed at the positions of `ids` (a superset).
ExponentMatrix Expand(const PolyZonotope& z, const FactorIds& ids) {
  ExponentMatrix out = ExponentMatrix::Zero(static_cast<int>(ids.size()), z.dependent());
  size_t k = 0;
  for (size_t row = 0; row < z.ids.size(); ++row) {
    while (ids[k] != z.ids[row]) ++k;
    out.row(static_cast<int>(k)) = z.e.row(static_cast<int>(row));
  }
  return out;
}

template <typename M>
M HStack(const M& a, const M& b, int rows, const char* operation) {
  CheckCapacity(static_cast<int>(a.cols() + b.cols()), M::MaxColsAtCompileTime, "generators",
                operation);
  M out(rows, a.cols() + b.cols());
  if (a.cols()) out.leftCols(a.cols()) = a;
  if (b.cols()) out.rightCols(b.cols()) = b;
  return out;
}

// The box Σ|terms| as n independent generators (diagonal), only rows with a nonzero radius.
IndependentGenerators BoxOf(const SetVector& radius) {
  int count = 0;
  for (int i = 0; i < radius.size(); ++i) count += radius[i] > 0.0;
  IndependentGenerators out = IndependentGenerators::Zero(radius.size(), count);
  int col = 0;
  for (int i = 0; i < radius.size(); ++i) {
    if (radius[i] > 0.0) out(i, col++) = radius[i];
  }
  return out;
}

// Appends a dependent term to `out` (its first `h` columns so far) the way Compact merges
// terms, in the same order: an all-zero exponent goes into the centre, an exponent already
// present adds to that column. So a product never holds more columns than distinct monomials.
template <typename E>
void AddDependent(PolyZonotope& out, int& h, const SetVector& g, const Eigen::MatrixBase<E>& e) {
  if (out.ids.empty() || (e.array() == 0).all()) {
    out.c += g;
    return;
  }
  for (int k = 0; k < h; ++k) {
    if ((out.e.col(k).array() == e.array()).all()) {
      out.g.col(k) += g;
      return;
    }
  }
  CheckCapacity(h + 1, kMaxDependent, "dependent generators", "product");
  out.g.col(h) = g;
  out.e.col(h++) = e;
}

// Appends an independent generator unless it is exactly zero (Compact would drop it).
void AddIndependent(PolyZonotope& out, int& q, const SetVector& g) {
  if ((g.array() == 0.0).all()) return;
  CheckCapacity(q + 1, kMaxIndependent, "independent generators", "product");
  out.gi.col(q++) = g;
}

// ⊇ {f(a, b)} for bilinear f(u, v, out) (see Multiply); f writes into `out`.
template <typename F>
PolyZonotope BilinearProduct(const PolyZonotope& a, const PolyZonotope& b, int out_dim, F f) {
  PolyZonotope out;
  out.ids = UnionIds(a.ids, b.ids);
  const ExponentMatrix ea = Expand(a, out.ids), eb = Expand(b, out.ids);
  const int p = static_cast<int>(out.ids.size());
  const int ha = a.dependent(), hb = b.dependent();
  out.c.resize(out_dim);
  f(a.c, b.c, out.c);
  out.g.resize(out_dim, kMaxDependent);
  out.e.resize(p, kMaxDependent);
  SetVector term(out_dim);
  int h = 0;
  for (int i = 0; i < ha; ++i) {
    f(a.g.col(i), b.c, term);
    AddDependent(out, h, term, ea.col(i));
  }
  for (int j = 0; j < hb; ++j) {
    f(a.c, b.g.col(j), term);
    AddDependent(out, h, term, eb.col(j));
  }
  for (int i = 0; i < ha; ++i) {
    for (int j = 0; j < hb; ++j) {
      f(a.g.col(i), b.g.col(j), term);
      AddDependent(out, h, term, ea.col(i) + eb.col(j));
    }
  }
  out.g.conservativeResize(out_dim, h);
  out.e.conservativeResize(p, h);
  // Every term with an independent factor β: |β·(anything in [−1, 1])| ≤ 1, so each such
  // product is a new independent generator (a fresh factor).
  const int qa = a.independent(), qb = b.independent();
  out.gi.resize(out_dim, kMaxIndependent);
  int q = 0;
  for (int i = 0; i < qa; ++i) {
    f(a.gi.col(i), b.c, term);
    AddIndependent(out, q, term);
    for (int j = 0; j < hb; ++j) {
      f(a.gi.col(i), b.g.col(j), term);
      AddIndependent(out, q, term);
    }
    for (int j = 0; j < qb; ++j) {
      f(a.gi.col(i), b.gi.col(j), term);
      AddIndependent(out, q, term);
    }
  }
  for (int j = 0; j < qb; ++j) {
    f(a.c, b.gi.col(j), term);
    AddIndependent(out, q, term);
    for (int i = 0; i < ha; ++i) {
      f(a.g.col(i), b.gi.col(j), term);
      AddIndependent(out, q, term);
    }
  }
  out.gi.conservativeResize(out_dim, q);
  return Compact(std::move(out));
}

double Binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

}  // namespace

namespace internal {
void CheckMapShape(Eigen::Index rows, Eigen::Index cols, const char* what) {
  TRIPRTD_THROW_UNLESS(rows <= kMaxDim && cols <= kMaxDim,
                       what << ": a " << rows << "×" << cols << " map exceeds the capacity "
                            << kMaxDim << "×" << kMaxDim << " (poly_zonotope.h)");
}
}  // namespace internal

FactorId NewFactorId() {
  static std::atomic<FactorId> next{kFirstFreshId};
  return next++;
}

PolyZonotope PolyZonotope::Point(const SetVector& c) {
  PolyZonotope z;
  z.c = c;
  z.g.resize(c.size(), 0);
  z.e.resize(0, 0);
  z.gi.resize(c.size(), 0);
  return z;
}

PolyZonotope PolyZonotope::Linear(const SetVector& c, const SetVector& g, FactorId id) {
  TRIPRTD_THROW_UNLESS(c.size() == g.size(), "PolyZonotope::Linear: c and g differ in size");
  PolyZonotope z = Point(c);
  z.g = g;
  z.e = ExponentMatrix::Ones(1, 1);
  z.ids = {id};
  return z;
}

void PolyZonotope::Validate() const {
  const int n = dim();
  TRIPRTD_THROW_UNLESS(g.rows() == n && gi.rows() == n, "PolyZonotope: generator rows "
                                                            << g.rows() << "/" << gi.rows()
                                                            << " differ from dimension " << n);
  TRIPRTD_THROW_UNLESS(e.cols() == g.cols() && e.rows() == static_cast<int>(ids.size()),
                       "PolyZonotope: exponent matrix is " << e.rows() << "×" << e.cols()
                                                           << ", expected " << ids.size() << "×"
                                                           << g.cols());
  for (size_t k = 1; k < ids.size(); ++k) {
    TRIPRTD_THROW_UNLESS(ids[k - 1] < ids[k], "PolyZonotope: ids must be strictly increasing");
  }
  TRIPRTD_THROW_UNLESS(e.size() == 0 || e.minCoeff() >= 0, "PolyZonotope: negative exponent");
  TRIPRTD_THROW_UNLESS(c.allFinite() && g.allFinite() && gi.allFinite(),
                       "PolyZonotope: non-finite centre or generator");
}

Eigen::VectorXd PolyZonotope::Evaluate(const Eigen::VectorXd& values,
                                       const Eigen::VectorXd& beta) const {
  TRIPRTD_THROW_UNLESS(values.size() == static_cast<Eigen::Index>(ids.size()),
                       "PolyZonotope::Evaluate: " << values.size() << " factor values for "
                                                  << ids.size() << " factors");
  TRIPRTD_THROW_UNLESS(beta.size() == 0 || beta.size() == gi.cols(),
                       "PolyZonotope::Evaluate: " << beta.size() << " independent values for "
                                                  << gi.cols() << " generators");
  Eigen::VectorXd out = c;
  for (int i = 0; i < g.cols(); ++i) {
    double m = 1.0;
    for (int k = 0; k < e.rows(); ++k) m *= std::pow(values[k], e(k, i));
    out += m * g.col(i);
  }
  if (beta.size()) out += gi * beta;
  return out;
}

PolyZonotope Compact(PolyZonotope z) {
  const int n = z.dim(), p = static_cast<int>(z.ids.size());
  // Unique exponent columns by linear search (the sets here hold tens of generators), merged
  // in place: column h takes the next new exponent, h <= i always.
  int h = 0;
  for (int i = 0; i < z.dependent(); ++i) {
    if (p == 0 || (z.e.col(i).array() == 0).all()) {
      z.c += z.g.col(i);
      continue;
    }
    int found = -1;
    for (int k = 0; k < h && found < 0; ++k) {
      if ((z.e.col(k).array() == z.e.col(i).array()).all()) found = k;
    }
    if (found >= 0) {
      z.g.col(found) += z.g.col(i);
    } else {
      if (h != i) {
        z.g.col(h) = z.g.col(i);
        z.e.col(h) = z.e.col(i);
      }
      ++h;
    }
  }
  // Drop exactly-zero generators (never small ones) and factor rows no longer used.
  std::array<int, kMaxDependent> keep_cols{};
  int kept = 0;
  std::array<char, kMaxFactors> used{};
  for (int k = 0; k < h; ++k) {
    if ((z.g.col(k).array() == 0.0).all()) continue;
    keep_cols[kept++] = k;
    for (int r = 0; r < p; ++r) used[r] = static_cast<char>(used[r] || z.e(r, k) != 0);
  }
  PolyZonotope out;
  out.c = z.c;
  for (int r = 0; r < p; ++r) {
    if (used[r]) out.ids.push_back(z.ids[r]);
  }
  out.g.resize(n, kept);
  out.e.resize(static_cast<int>(out.ids.size()), kept);
  for (int k = 0; k < kept; ++k) {
    out.g.col(k) = z.g.col(keep_cols[k]);
    for (int r = 0, row = 0; r < p; ++r) {
      if (used[r]) out.e(row++, k) = z.e(r, keep_cols[k]);
    }
  }
  int q = 0;
  for (int j = 0; j < z.independent(); ++j) q += !(z.gi.col(j).array() == 0.0).all();
  out.gi.resize(n, q);
  for (int j = 0, k = 0; j < z.independent(); ++j) {
    if (!(z.gi.col(j).array() == 0.0).all()) out.gi.col(k++) = z.gi.col(j);
  }
  return out;
}

PolyZonotope ExactPlus(const PolyZonotope& a, const PolyZonotope& b) {
  TRIPRTD_THROW_UNLESS(a.dim() == b.dim(),
                       "ExactPlus: dimensions " << a.dim() << " and " << b.dim());
  PolyZonotope out;
  out.ids = UnionIds(a.ids, b.ids);
  const int n = a.dim(), p = static_cast<int>(out.ids.size());
  out.c = a.c + b.c;
  out.g = HStack(a.g, b.g, n, "ExactPlus");
  out.e = HStack(Expand(a, out.ids), Expand(b, out.ids), p, "ExactPlus");
  out.gi = HStack(a.gi, b.gi, n, "ExactPlus");
  return Compact(std::move(out));
}

PolyZonotope MinkowskiSum(const PolyZonotope& a, const PolyZonotope& b) {
  PolyZonotope fresh = b;
  for (FactorId& id : fresh.ids) id = NewFactorId();  // increasing, and above every other id
  return ExactPlus(a, fresh);
}

PolyZonotope LinearMap(const SetMap& m, const PolyZonotope& z) {
  TRIPRTD_THROW_UNLESS(m.cols() == z.dim(), "LinearMap: matrix has " << m.cols()
                                                                     << " columns for dimension "
                                                                     << z.dim());
  PolyZonotope out;
  out.c = m * z.c;
  out.g = m * z.g;
  out.e = z.e;
  out.ids = z.ids;
  out.gi = m * z.gi;
  return Compact(std::move(out));
}

PolyZonotope IntervalMap(const Eigen::MatrixXd& lo, const Eigen::MatrixXd& hi,
                         const PolyZonotope& z) {
  TRIPRTD_THROW_UNLESS(lo.rows() == hi.rows() && lo.cols() == hi.cols() && lo.cols() == z.dim(),
                       "IntervalMap: bounds and set do not match");
  TRIPRTD_THROW_UNLESS((lo.array() <= hi.array()).all(), "IntervalMap: lo > hi somewhere");
  const Eigen::MatrixXd mid = 0.5 * (lo + hi), rad = 0.5 * (hi - lo);
  Eigen::VectorXd zlo, zhi;
  IntervalHull(z, &zlo, &zhi);
  const Eigen::VectorXd magnitude = zlo.cwiseAbs().cwiseMax(zhi.cwiseAbs());
  PolyZonotope out = LinearMap(mid, z);
  out.gi = HStack(out.gi, BoxOf(rad * magnitude), out.dim(), "IntervalMap");
  return out;
}

MatPolyZonotope RotationOf(const PolyZonotope& u) {
  TRIPRTD_THROW_UNLESS(u.dim() == 2, "RotationOf: expects (cos, sin), got dimension " << u.dim());
  // Column-major R = [cos −sin; sin cos] = (cos, sin, −sin, cos).
  Eigen::Matrix<double, 4, 2> map;
  map << 1, 0, 0, 1, 0, -1, 1, 0;
  return {2, 2, LinearMap(map, u)};
}

PolyZonotope Multiply(const MatPolyZonotope& m, const PolyZonotope& x) {
  TRIPRTD_THROW_UNLESS(
      m.cols == x.dim() && m.z.dim() == m.rows * m.cols,
      "Multiply: " << m.rows << "×" << m.cols << " matrix set and dimension " << x.dim());
  const int rows = m.rows, cols = m.cols;
  return BilinearProduct(m.z, x, rows, [rows, cols](const auto& a, const auto& v, auto&& out) {
    out.noalias() = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>(
                        a.data(), rows, cols, Eigen::OuterStride<>(rows)) *
                    v;
  });
}

PolyZonotope ScalarTimes(const PolyZonotope& s, const PolyZonotope& x) {
  TRIPRTD_THROW_UNLESS(s.dim() == 1, "ScalarTimes: the scalar set has dimension " << s.dim());
  return BilinearProduct(s, x, x.dim(),
                         [](const auto& a, const auto& v, auto&& out) { out = a[0] * v; });
}

bool AllEven(const ExponentMatrix& e, int column) {
  for (int k = 0; k < e.rows(); ++k) {
    if (e(k, column) % 2 != 0) return false;
  }
  return true;
}

PolyZonotope Reduce(const PolyZonotope& z, const FactorIds& keep, int max_dependent,
                    int max_independent) {
  const int n = z.dim();
  TRIPRTD_THROW_UNLESS(
      max_independent >= n && max_dependent >= 0,
      "Reduce: need max_independent >= dimension " << n << " and max_dependent >= 0");
  PolyZonotope out = z;
  SetVector radius = SetVector::Zero(n);
  // Dependent generators with a factor outside `keep`, smallest first, until few enough.
  if (z.dependent() > max_dependent) {
    std::array<char, kMaxFactors> keep_row{};
    for (size_t k = 0; k < z.ids.size(); ++k) {
      keep_row[k] = static_cast<char>(std::find(keep.begin(), keep.end(), z.ids[k]) != keep.end());
    }
    std::array<int, kMaxDependent> candidates{};
    int candidate_count = 0;
    for (int i = 0; i < z.dependent(); ++i) {
      bool only_kept = true;
      for (size_t k = 0; k < z.ids.size(); ++k) {
        if (z.e(static_cast<int>(k), i) != 0 && !keep_row[k]) only_kept = false;
      }
      if (!only_kept) candidates[candidate_count++] = i;
    }
    std::array<double, kMaxDependent> norms{};
    for (int i = 0; i < z.dependent(); ++i) norms[i] = z.g.col(i).norm();
    std::sort(candidates.begin(), candidates.begin() + candidate_count,
              [&](int a, int b) { return norms[a] < norms[b]; });
    const int excess = std::min(z.dependent() - max_dependent, candidate_count);
    std::array<char, kMaxDependent> boxed{};
    for (int k = 0; k < excess; ++k) {
      const int i = candidates[k];
      boxed[i] = 1;
      if (AllEven(z.e, i)) {  // g·m with m ∈ [0, 1]: centre g/2, radius |g|/2
        out.c += 0.5 * z.g.col(i);
        radius += 0.5 * z.g.col(i).cwiseAbs();
      } else {
        radius += z.g.col(i).cwiseAbs();
      }
    }
    int h = 0;
    for (int i = 0; i < z.dependent(); ++i) h += !boxed[i];
    out.g.resize(n, h);
    out.e.resize(z.e.rows(), h);
    for (int i = 0, col = 0; i < z.dependent(); ++i) {
      if (boxed[i]) continue;
      out.g.col(col) = z.g.col(i);
      out.e.col(col++) = z.e.col(i);
    }
  }
  // Independent generators: keep the largest, box the rest.
  IndependentGenerators kept_gi = z.gi;
  if (z.independent() + (radius.array() > 0).count() > max_independent) {
    std::array<int, kMaxIndependent> order{};
    std::iota(order.begin(), order.begin() + z.independent(), 0);
    std::array<double, kMaxIndependent> norms{};
    for (int j = 0; j < z.independent(); ++j) norms[j] = z.gi.col(j).norm();
    std::sort(order.begin(), order.begin() + z.independent(),
              [&](int a, int b) { return norms[a] > norms[b]; });
    const int keep_count = std::max(0, std::min<int>(max_independent - n, z.independent()));
    kept_gi.resize(n, keep_count);
    for (int k = 0; k < z.independent(); ++k) {
      if (k < keep_count) {
        kept_gi.col(k) = z.gi.col(order[k]);
      } else {
        radius += z.gi.col(order[k]).cwiseAbs();
      }
    }
  }
  out.gi = HStack(kept_gi, BoxOf(radius), n, "Reduce");
  return Compact(std::move(out));
}

Zonotope ToZonotope(const PolyZonotope& z) {
  Zonotope out;
  out.c = z.c;
  out.g.resize(z.dim(), z.dependent() + z.independent());
  for (int i = 0; i < z.dependent(); ++i) {
    if (AllEven(z.e, i)) {
      out.c += 0.5 * z.g.col(i);
      out.g.col(i) = 0.5 * z.g.col(i);
    } else {
      out.g.col(i) = z.g.col(i);
    }
  }
  if (z.independent()) out.g.rightCols(z.independent()) = z.gi;
  return out;
}

void IntervalHull(const PolyZonotope& z, Eigen::VectorXd* lo, Eigen::VectorXd* hi) {
  const Zonotope zz = ToZonotope(z);
  const Eigen::VectorXd r = zz.g.cwiseAbs().rowwise().sum();
  *lo = zz.c - r;
  *hi = zz.c + r;
}

PolyZonotope SliceAtPoint(const PolyZonotope& z, FactorId id, double value) {
  TRIPRTD_THROW_UNLESS(std::isfinite(value) && value >= -1.0 && value <= 1.0,
                       "SliceAtPoint: value must be in [-1, 1], got " << value);
  const auto it = std::find(z.ids.begin(), z.ids.end(), id);
  if (it == z.ids.end()) return z;
  const int row = static_cast<int>(it - z.ids.begin());
  PolyZonotope out = z;
  for (int i = 0; i < z.dependent(); ++i) {
    out.g.col(i) *= std::pow(value, z.e(row, i));
    out.e(row, i) = 0;
  }
  return Compact(std::move(out));
}

PolyZonotope SliceOnInterval(const PolyZonotope& z, FactorId id, double lo, double hi) {
  TRIPRTD_THROW_UNLESS(
      std::isfinite(lo) && std::isfinite(hi) && -1.0 <= lo && lo <= hi && hi <= 1.0,
      "SliceOnInterval: need -1 <= lo <= hi <= 1, got [" << lo << ", " << hi << "]");
  const auto it = std::find(z.ids.begin(), z.ids.end(), id);
  if (it == z.ids.end()) return z;
  const int row = static_cast<int>(it - z.ids.begin());
  const double m = 0.5 * (lo + hi), r = 0.5 * (hi - lo);
  PolyZonotope out = z;
  out.g.resize(z.dim(), kMaxDependent);
  out.e.resize(z.e.rows(), kMaxDependent);
  int h = 0;
  for (int i = 0; i < z.dependent(); ++i) {
    const int power = z.e(row, i);
    for (int t = 0; t <= power; ++t) {  // (m + r α')^power = Σ C(power, t) m^(power−t) r^t α'^t
      const double coeff = Binomial(power, t) * std::pow(m, power - t) * std::pow(r, t);
      Eigen::Matrix<int, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxFactors, 1> e = z.e.col(i);
      e[row] = t;
      AddDependent(out, h, coeff * z.g.col(i), e);
    }
  }
  out.g.conservativeResize(z.dim(), h);
  out.e.conservativeResize(z.e.rows(), h);
  return Compact(std::move(out));
}

SetVector EvaluateIn(const PolyZonotope& z, FactorId id, double value, SetVector* derivative) {
  TRIPRTD_THROW_UNLESS(
      z.independent() == 0 && (z.ids.empty() || (z.ids.size() == 1 && z.ids[0] == id)),
      "EvaluateIn: the set depends on more than factor " << id);
  SetVector v = z.c;
  if (derivative) *derivative = SetVector::Zero(z.dim());
  for (int i = 0; i < z.dependent(); ++i) {
    const int p = z.e(0, i);
    v += std::pow(value, p) * z.g.col(i);
    if (derivative && p > 0) *derivative += p * std::pow(value, p - 1) * z.g.col(i);
  }
  return v;
}

SplitResult SplitOnFactor(const PolyZonotope& z, FactorId id) {
  SplitResult out;
  const auto it = std::find(z.ids.begin(), z.ids.end(), id);
  const int row = it == z.ids.end() ? -1 : static_cast<int>(it - z.ids.begin());
  boost::container::static_vector<int, kMaxDependent> poly_cols, rest_cols;
  for (int i = 0; i < z.dependent(); ++i) {
    bool only_id = row >= 0 && z.e(row, i) > 0;
    for (int k = 0; k < z.e.rows() && only_id; ++k) only_id = k == row || z.e(k, i) == 0;
    (only_id ? poly_cols : rest_cols).push_back(i);
  }
  const int np = static_cast<int>(poly_cols.size()), nr = static_cast<int>(rest_cols.size());
  out.poly = PolyZonotope::Point(z.c);
  out.poly.g.resize(z.dim(), np);
  out.poly.e.resize(np == 0 ? 0 : 1, np);
  for (int k = 0; k < np; ++k) {
    out.poly.g.col(k) = z.g.col(poly_cols[k]);
    out.poly.e(0, k) = z.e(row, poly_cols[k]);
  }
  if (np > 0) out.poly.ids = {id};
  PolyZonotope rest = PolyZonotope::Point(SetVector::Zero(z.dim()));
  rest.ids = z.ids;
  rest.g.resize(z.dim(), nr);
  rest.e.resize(z.e.rows(), nr);
  for (int k = 0; k < nr; ++k) {
    rest.g.col(k) = z.g.col(rest_cols[k]);
    rest.e.col(k) = z.e.col(rest_cols[k]);
  }
  rest.gi = z.gi;
  out.buffer = ToZonotope(rest);
  return out;
}

std::vector<Eigen::Vector2d> Vertices2d(const Zonotope& z) {
  TRIPRTD_THROW_UNLESS(z.c.size() == 2, "Vertices2d: the zonotope is not 2-D");
  // Generators turned into the upper half-plane and sorted by angle; walking them from the
  // lowest point traces the boundary counter-clockwise, then back with the signs flipped.
  std::vector<Eigen::Vector2d> g;
  Eigen::Vector2d lowest = z.c;
  for (int j = 0; j < z.g.cols(); ++j) {
    Eigen::Vector2d v = z.g.col(j);
    if (v.norm() == 0.0) continue;
    if (v.y() < 0 || (v.y() == 0 && v.x() < 0)) v = -v;
    g.push_back(v);
    lowest -= v;
  }
  std::sort(g.begin(), g.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return std::atan2(a.y(), a.x()) < std::atan2(b.y(), b.x());
  });
  std::vector<Eigen::Vector2d> out = {lowest};
  for (const Eigen::Vector2d& v : g) out.push_back(out.back() + 2.0 * v);
  for (const Eigen::Vector2d& v : g) out.push_back(out.back() - 2.0 * v);
  out.pop_back();  // back at the start
  return out;
}

bool Contains2d(const Zonotope& z, const Eigen::Vector2d& point, double tolerance) {
  TRIPRTD_THROW_UNLESS(z.c.size() == 2, "Contains2d: the zonotope is not 2-D");
  const Eigen::Vector2d d = point - z.c;
  // A 2-D zonotope is the intersection of the slabs normal to its generators (its edges are
  // parallel to them); the coordinate axes are added for degenerate (flat) zonotopes.
  std::vector<Eigen::Vector2d> normals = {{1, 0}, {0, 1}};
  for (int j = 0; j < z.g.cols(); ++j) {
    const double norm = z.g.col(j).norm();
    if (norm > 0) normals.emplace_back(-z.g(1, j) / norm, z.g(0, j) / norm);
  }
  for (const Eigen::Vector2d& n : normals) {
    const double support = (n.transpose() * z.g).cwiseAbs().sum();
    if (std::abs(n.dot(d)) > support + tolerance) return false;
  }
  return true;
}

}  // namespace triprtd::reach
