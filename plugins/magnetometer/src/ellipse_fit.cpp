#include "pdrnav/magnetometer/ellipse_fit.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <ceres/ceres.h>

namespace pdrnav::magnetometer {

namespace {

// Sampson distance f / |grad f| of q to the ellipse (q - c)^T M (q - c) = 1, with
// x = [c_x, c_y, M_11, M_12, M_22]. Huber on the algebraic f would not reject outliers (f
// grows quadratically with the distance and is scaled by M); this is ~ the geometric distance.
template <typename T>
T sampson(const T* x, double qx, double qy) {
  const T ux = T(qx) - x[0];
  const T uy = T(qy) - x[1];
  const T gx = x[2] * ux + x[3] * uy;  // (M u); grad f = 2 M u
  const T gy = x[3] * ux + x[4] * uy;
  const T f = ux * gx + uy * gy - T(1.0);
  using std::sqrt;
  return f / (T(2.0) * sqrt(gx * gx + gy * gy));
}

struct SampsonResidual {
  double qx, qy, scale_uT;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = T(scale_uT) * sampson(x, qx, qy);
    return true;
  }
};

// Weighted least squares of Eq. 11 (a x^2 + b y^2 + c xy + d x + e y = 1) in normalised
// coordinates. The centre is the exact stationary point of the conic rather than Eq. 12,
// whose derivation (Eq. 9) drops the x_c^2 terms and is biased for a real hard iron.
bool algebraic_fit(const std::vector<Eigen::Vector2d>& q, const std::vector<double>& w, double* x) {
  Eigen::Matrix<double, 5, 5> ata = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 1> atb = Eigen::Matrix<double, 5, 1>::Zero();
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double px = q[i].x(), py = q[i].y();
    Eigen::Matrix<double, 5, 1> row;
    row << px * px, py * py, px * py, px, py;
    ata.noalias() += w[i] * row * row.transpose();
    atb.noalias() += w[i] * row;
  }
  const Eigen::LDLT<Eigen::Matrix<double, 5, 5>> ldlt(ata);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, 5, 1> k = ldlt.solve(atb);
  Eigen::Matrix2d m0;
  m0 << k(0), k(2) / 2.0, k(2) / 2.0, k(1);  // Eq. 14's matrix before re-centring
  if (!(m0.determinant() > 0.0 && m0(0, 0) > 0.0)) return false;  // not an ellipse
  const Eigen::Vector2d c = -0.5 * m0.inverse() * Eigen::Vector2d(k(3), k(4));
  const double rhs = 1.0 + c.dot(m0 * c);  // Eq. 8 -> Eq. 13: move the constant to the right
  if (!(rhs > 0.0)) return false;
  const Eigen::Matrix2d m = m0 / rhs;
  x[0] = c.x();
  x[1] = c.y();
  x[2] = m(0, 0);
  x[3] = m(0, 1);
  x[4] = m(1, 1);
  return true;
}

bool positive_definite(const double* x) { return x[2] > 0.0 && x[2] * x[4] - x[3] * x[3] > 0.0; }

}  // namespace

double robust_sigma(std::vector<double> r) {
  if (r.empty()) return 0.0;
  for (double& v : r) v = std::abs(v);
  auto mid = r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2);
  std::nth_element(r.begin(), mid, r.end());
  return 1.4826 * *mid;
}

double Ellipse::sampson_distance(const Eigen::Vector2d& p) const {
  const double x[5] = {centre_uT.x(), centre_uT.y(), M(0, 0), M(0, 1), M(1, 1)};
  return sampson(x, p.x(), p.y());
}

EllipseFit EllipseFitter::fit(std::span<const Eigen::Vector2d> p) const {
  const std::size_t n = p.size();
  if (n < 5) throw std::invalid_argument("ellipse fit needs at least 5 points");

  // Normalise (mean 0, RMS radius 1) so Eq. 11's design matrix and Ceres' parameters are
  // well scaled; residuals are scaled back to uT so the Huber threshold stays in uT.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& v : p) mean += v;
  mean /= static_cast<double>(n);
  double ss = 0.0;
  for (const auto& v : p) ss += (v - mean).squaredNorm();
  const double s = std::sqrt(ss / static_cast<double>(n));
  if (!(s > 0.0)) throw std::runtime_error("ellipse fit: all points coincide");
  std::vector<Eigen::Vector2d> q(n);
  for (std::size_t i = 0; i < n; ++i) q[i] = (p[i] - mean) / s;

  const double delta = o_.huber_k * o_.noise_uT;
  std::vector<double> w(n, 1.0);
  auto reweight = [&](const double* x) {
    for (std::size_t i = 0; i < n; ++i) {
      const double r = std::abs(s * sampson(x, q[i].x(), q[i].y()));
      w[i] = r <= delta ? 1.0 : delta / r;
    }
  };
  auto to_ellipse = [&](const double* x) {
    Ellipse e;
    e.centre_uT = mean + s * Eigen::Vector2d(x[0], x[1]);
    e.M << x[2], x[3], x[3], x[4];
    e.M /= s * s;
    return e;
  };

  EllipseFit out;
  double x[5];
  if (!algebraic_fit(q, w, x)) throw std::runtime_error("ellipse fit: the points fit no ellipse (Eq. 11)");
  out.algebraic = to_ellipse(x);
  out.converged = true;
  if (o_.robust) {
    // Huber-reweighted algebraic fits: a warm start that outliers have not dragged far.
    for (int it = 0; it < o_.warm_start_iterations; ++it) {
      reweight(x);
      double y[5];
      if (!algebraic_fit(q, w, y)) break;
      std::copy(y, y + 5, x);
    }
    // Section 3.4: Huber M-estimate on the Sampson distance.
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    ceres::HuberLoss huber(delta);
    for (std::size_t i = 0; i < n; ++i) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SampsonResidual, 1, 5>(
                                   new SampsonResidual{q[i].x(), q[i].y(), s}),
                               &huber, x);
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = o_.max_solver_iterations;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    out.solver_iterations = static_cast<int>(summary.iterations.size());
    out.converged = summary.termination_type == ceres::CONVERGENCE && positive_definite(x);
    out.message = summary.BriefReport();
    if (!positive_definite(x)) throw std::runtime_error("ellipse fit: the robust refinement left the ellipse");
  }
  out.ellipse = to_ellipse(x);

  // Eq. 14: M = U Sigma V^T. M is symmetric positive definite, so U = V: the axes are U's
  // columns (the paper's A = U V^T is then I) and the semi-axes are 1/sqrt(Sigma_ii). Eq. 15
  // then reads U diag(sqrt(Sigma_ii)) U^T = M^(1/2): ellipse -> unit circle; scaled by the
  // equal-area radius so the corrected field stays in uT.
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(out.ellipse.M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector2d sigma = svd.singularValues();  // descending: minor axis first
  const Eigen::Matrix2d u = svd.matrixU();
  out.semi_axes_uT = Eigen::Vector2d(1.0 / std::sqrt(sigma(1)), 1.0 / std::sqrt(sigma(0)));
  out.axes.col(0) = u.col(1);
  out.axes.col(1) = u.col(0);
  out.radius_uT = std::sqrt(out.semi_axes_uT(0) * out.semi_axes_uT(1));
  out.soft_iron_correction = out.radius_uT * u * sigma.cwiseSqrt().asDiagonal() * u.transpose();
  out.hard_iron_uT = out.ellipse.centre_uT;  // Eq. 12

  out.residuals_uT.resize(n);
  out.weights.resize(n);
  double rss = 0.0;
  std::size_t inliers = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = out.ellipse.sampson_distance(p[i]);
    out.residuals_uT[i] = r;
    out.weights[i] = std::abs(r) <= delta ? 1.0 : delta / std::abs(r);
    if (out.weights[i] >= 1.0) {
      rss += r * r;
      ++inliers;
    }
  }
  out.rms_uT = inliers ? std::sqrt(rss / static_cast<double>(inliers)) : 0.0;
  out.robust_sigma_uT = robust_sigma(out.residuals_uT);
  return out;
}

}  // namespace pdrnav::magnetometer
