// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: classical MDS by a block Krylov eigensolver, and Kruskal's stress-1.
#include "core/collection/classical_mds.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/errors.h"
#include "core/common/rng.h"

namespace topomorph {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// B = −½ J D⁽²⁾ J applied to a block of vectors without forming B: centre the columns, multiply by
// the squared distances (one pass over d), centre again.
class CentredOperator {
 public:
  CentredOperator(const DistanceMatrix& d, double fill) : d_(d), fill_(fill) {}

  [[nodiscard]] Matrix apply(const Matrix& x) const {
    const std::size_t n = d_.size();
    const auto cols = static_cast<std::size_t>(x.cols());
    // Row-major copies, so that the inner loop reads and writes contiguous memory.
    const RowMatrix y = x.rowwise() - x.colwise().mean();
    RowMatrix z = RowMatrix::Zero(x.rows(), x.cols());
    const double* values = d_.values().data();
    const double* yv = y.data();
    std::vector<double> acc(cols);
    for (std::size_t i = 0; i < n; ++i) {
      // Row i of D⁽²⁾ times y, accumulated in a fixed order (no dependence on threads or blocking);
      // the diagonal is 0 and adds nothing.
      const double* row = values + i * n;
      std::fill(acc.begin(), acc.end(), 0.0);
      for (std::size_t j = 0; j < n; ++j) {
        const double v = std::isnan(row[j]) ? fill_ : row[j];
        const double w = v * v;
        const double* yj = yv + j * cols;
        for (std::size_t c = 0; c < cols; ++c) acc[c] += w * yj[c];
      }
      for (std::size_t c = 0; c < cols; ++c) z(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) = acc[c];
    }
    z.rowwise() -= z.colwise().mean();
    return Matrix(-0.5 * z);
  }

 private:
  const DistanceMatrix& d_;
  double fill_;
};

// Orthonormalises the columns of w against `basis` and each other; a column that vanishes (the
// Krylov space ran out of new directions) is replaced by a fresh random direction. Returns how
// many columns are kept (fewer only when the whole space orthogonal to the constant is spanned).
Eigen::Index orthonormalise(Matrix& w, const Matrix& basis, Eigen::Index used, Rng& rng) {
  const Eigen::Index n = w.rows();
  const Eigen::Index room = (n - 1) - used;  // dimension left orthogonal to the constant and the basis
  const Eigen::Index cols = std::min<Eigen::Index>(w.cols(), std::max<Eigen::Index>(room, 0));
  Matrix out(n, cols);
  Eigen::Index kept = 0;
  for (Eigen::Index c = 0; c < cols; ++c) {
    Vector v = w.col(c);
    for (int attempt = 0; attempt < 4; ++attempt) {
      const double before = v.norm();
      for (int pass = 0; pass < 2; ++pass) {
        v.array() -= v.mean();
        if (used > 0) v -= basis.leftCols(used) * (basis.leftCols(used).transpose() * v);
        if (kept > 0) v -= out.leftCols(kept) * (out.leftCols(kept).transpose() * v);
      }
      const double after = v.norm();
      if (after > 1e-10 * std::max(before, 1e-300) && after > 0.0) break;
      for (Eigen::Index r = 0; r < n; ++r) v(r) = rng.normal();
    }
    const double norm = v.norm();
    if (norm == 0.0) continue;
    out.col(kept++) = v / norm;
  }
  w = out.leftCols(kept);
  return kept;
}

// Sign convention: the largest-magnitude entry (lowest index on ties) is positive.
void fix_sign(Vector& u) {
  Eigen::Index at = 0;
  for (Eigen::Index i = 1; i < u.size(); ++i)
    if (std::abs(u(i)) > std::abs(u(at))) at = i;
  if (u.size() > 0 && u(at) < 0.0) u = -u;
}

}  // namespace

MdsResult embed_mds(const DistanceMatrix& d, const MdsOptions& options) {
  TOPOMORPH_CHECK(options.block_size >= 1, "embed_mds: block_size must be at least 1");
  TOPOMORPH_CHECK(options.max_basis >= 2 * options.block_size, "embed_mds: max_basis must be at least 2 × block_size");
  require_symmetric(d, "embed_mds");
  const std::size_t n = d.size();
  MdsResult out;
  out.points.assign(n, Vec2::Zero());
  if (n < 2) {
    out.converged = true;
    return out;
  }
  const CentredOperator op(d, missing_fill(d, options.missing));
  const auto rows = static_cast<Eigen::Index>(n);
  const Eigen::Index block = static_cast<Eigen::Index>(options.block_size);
  const Eigen::Index cap = std::min<Eigen::Index>(static_cast<Eigen::Index>(options.max_basis), rows - 1);
  Rng rng(options.seed);

  Matrix start(rows, block);
  for (Eigen::Index c = 0; c < block; ++c)
    for (Eigen::Index r = 0; r < rows; ++r) start(r, c) = rng.normal();

  Vector u1, u2;
  double theta1 = 0.0, theta2 = 0.0;
  while (true) {
    // One Krylov cycle: V = [W₀, BW₀, B²W₀, ...] orthonormalised, BV kept alongside, so the
    // projected matrix H = Vᵀ B V and the residuals come without extra operator applications.
    Matrix v(rows, cap), bv(rows, cap);
    Eigen::Index used = 0;
    Matrix w = start;
    bool exhausted = false;
    while (used < cap && !exhausted) {
      const Eigen::Index added = orthonormalise(w, v, used, rng);
      if (added == 0) break;
      const Eigen::Index take = std::min(added, cap - used);
      v.middleCols(used, take) = w.leftCols(take);
      bv.middleCols(used, take) = op.apply(w.leftCols(take));
      out.products += static_cast<std::size_t>(take);
      used += take;
      exhausted = used >= rows - 1;

      const Matrix h0 = v.leftCols(used).transpose() * bv.leftCols(used);
      const Matrix h = 0.5 * (h0 + h0.transpose());
      const Eigen::SelfAdjointEigenSolver<Matrix> eig(h);
      const Eigen::Index top = used - 1, second = used >= 2 ? used - 2 : used - 1;  // ascending eigenvalues
      theta1 = eig.eigenvalues()(top);
      theta2 = used >= 2 ? eig.eigenvalues()(second) : 0.0;
      const Vector y1 = eig.eigenvectors().col(top), y2 = eig.eigenvectors().col(second);
      u1 = v.leftCols(used) * y1;
      u2 = v.leftCols(used) * y2;
      out.residuals[0] = (bv.leftCols(used) * y1 - theta1 * u1).norm();
      out.residuals[1] = used >= 2 ? (bv.leftCols(used) * y2 - theta2 * u2).norm() : 0.0;
      const double scale = std::max(std::abs(theta1), std::numeric_limits<double>::min());
      if (exhausted || (out.residuals[0] <= options.tolerance * scale && out.residuals[1] <= options.tolerance * scale)) {
        out.converged = true;
        break;
      }
      if (out.products >= options.max_products) break;
      w = bv.middleCols(used - take, take);
    }
    if (out.converged || out.products >= options.max_products || used == 0) break;
    // Explicit restart from the best Ritz vectors of this cycle (the two wanted and, for the rest of
    // the block, the next ones down).
    const Matrix h0 = v.leftCols(used).transpose() * bv.leftCols(used);
    const Eigen::SelfAdjointEigenSolver<Matrix> eig(0.5 * (h0 + h0.transpose()));
    const Eigen::Index keep = std::min(block, used);
    start = v.leftCols(used) * eig.eigenvectors().rightCols(keep);
    ++out.restarts;
  }
  fix_sign(u1);
  fix_sign(u2);
  out.eigenvalues = {theta1, theta2};
  const double s1 = theta1 > 0.0 ? std::sqrt(theta1) : 0.0, s2 = theta2 > 0.0 ? std::sqrt(theta2) : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    out.points[i] = Vec2(s1 * u1(r), u2.size() > 0 ? s2 * u2(r) : 0.0);
  }
  return out;
}

double kruskal_stress(const DistanceMatrix& d, const std::vector<Vec2>& points) {
  TOPOMORPH_CHECK(points.size() == d.size(),
                  "kruskal_stress: " + std::to_string(points.size()) + " points for " + std::to_string(d.size()) + " shapes");
  require_symmetric(d, "kruskal_stress");
  double misfit = 0.0, spread = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      const double delta = d(i, j);
      if (std::isnan(delta)) continue;
      const double e = (points[i] - points[j]).norm();
      misfit += (e - delta) * (e - delta);
      spread += e * e;
    }
  if (spread == 0.0) return misfit == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return std::sqrt(misfit / spread);
}

}  // namespace topomorph
