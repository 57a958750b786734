// GSL trust-region (Levenberg-Marquardt) fit of the scaling form with an analytic Jacobian.
#include "analysis/scaling_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include "analysis/linear_fit.hpp"

namespace phigamma {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Data {
  std::vector<double> P, G, w;  // w: weight 1 / sigma
  bool crossover = true;
  bool relative = true;  // no data errors: weights 1 / |G|, errors scaled by chi^2 / dof
};

// Parameters x = (G0, ln b, chi[, ln c, ln(chi - beta)]): chi > beta, so that P^chi is the low-
// pressure and P^beta the high-pressure branch (without it the two exponents can swap roles).
void model(const Data& d, const gsl_vector* x, size_t i, double& f, double grad[5]) {
  const double G0 = gsl_vector_get(x, 0), b = std::exp(gsl_vector_get(x, 1)), chi = gsl_vector_get(x, 2);
  const double lnP = std::log(d.P[i]);
  const double u = std::exp(chi * lnP);
  if (!d.crossover) {
    f = G0 + b * u;
    grad[0] = 1;
    grad[1] = b * u;
    grad[2] = b * u * lnP;
    return;
  }
  const double c = std::exp(gsl_vector_get(x, 3)), delta = std::exp(gsl_vector_get(x, 4));
  const double v = c * std::exp(delta * lnP), D = 1 + v;
  f = G0 + b * u / D;
  grad[0] = 1;
  grad[1] = b * u / D;
  grad[2] = b * u * lnP / D;
  grad[3] = -b * u * v / (D * D);
  grad[4] = -b * u * v * lnP * delta / (D * D);
}

int residuals(const gsl_vector* x, void* params, gsl_vector* r) {
  const Data& d = *static_cast<const Data*>(params);
  double grad[5];
  for (size_t i = 0; i < d.P.size(); ++i) {
    double f;
    model(d, x, i, f, grad);
    gsl_vector_set(r, i, d.w[i] * (f - d.G[i]));
  }
  return GSL_SUCCESS;
}

int jacobian(const gsl_vector* x, void* params, gsl_matrix* J) {
  const Data& d = *static_cast<const Data*>(params);
  double grad[5];
  for (size_t i = 0; i < d.P.size(); ++i) {
    double f;
    model(d, x, i, f, grad);
    for (size_t k = 0; k < x->size; ++k) gsl_matrix_set(J, i, k, d.w[i] * grad[k]);
  }
  return GSL_SUCCESS;
}

/// One Levenberg-Marquardt run from x0; fills the fit (in natural parameters) if it converges.
bool run(const Data& d, const std::vector<double>& x0, ScalingFit& out) {
  const size_t n = d.P.size(), p = x0.size();
  if (n <= p) return false;
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residuals;
  fdf.df = jacobian;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = p;
  fdf.params = const_cast<Data*>(&d);
  gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, n, p);
  gsl_vector_const_view xv = gsl_vector_const_view_array(x0.data(), p);
  gsl_multifit_nlinear_init(&xv.vector, &fdf, w);
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(500, 1e-12, 1e-12, 1e-12, nullptr, nullptr, &info, w);
  bool ok = status == GSL_SUCCESS;
  if (ok) {
    const gsl_vector* x = gsl_multifit_nlinear_position(w);
    const gsl_vector* r = gsl_multifit_nlinear_residual(w);
    double chi2 = 0;
    gsl_blas_ddot(r, r, &chi2);
    gsl_matrix* cov = gsl_matrix_alloc(p, p);
    gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, cov);
    const double scale = d.relative ? chi2 / static_cast<double>(n - p) : 1.0;
    auto err = [&](size_t k) { return std::sqrt(scale * gsl_matrix_get(cov, k, k)); };
    ScalingFit f;
    f.valid = std::isfinite(chi2);
    f.crossover = d.crossover;
    f.chi2 = chi2;
    f.n = static_cast<int>(n);
    f.G0 = gsl_vector_get(x, 0);
    f.b = std::exp(gsl_vector_get(x, 1));
    f.chi = gsl_vector_get(x, 2);
    f.G0_err = err(0);
    f.b_err = f.b * err(1);
    f.chi_err = err(2);
    f.c = f.beta = f.c_err = f.beta_err = kNaN;
    if (d.crossover) {
      const double delta = std::exp(gsl_vector_get(x, 4));
      f.c = std::exp(gsl_vector_get(x, 3));
      f.beta = f.chi - delta;
      f.c_err = f.c * err(3);
      // beta = chi - exp(x4): var = var(chi) + delta^2 var(x4) - 2 delta cov(chi, x4).
      const double cv = scale * gsl_matrix_get(cov, 2, 4);
      f.beta_err = std::sqrt(std::max(0.0, f.chi_err * f.chi_err + delta * delta * err(4) * err(4) - 2 * delta * cv));
      // Data without a crossover let the fit push c P^(chi - beta) out of their range (c -> 0 or
      // chi - beta -> infinity), where c and beta are not determined (an N = 128 ensemble gave
      // beta = -2.5e216 +- 0): only a crossover pressure inside the data makes a crossover fit.
      const double P_star = std::pow(f.c, -1 / delta);
      const auto [lo, hi] = std::minmax_element(d.P.begin(), d.P.end());
      const bool finite = std::isfinite(f.G0_err) && std::isfinite(f.b_err) && std::isfinite(f.chi_err) &&
                          std::isfinite(f.c_err) && std::isfinite(f.beta_err) && std::isfinite(f.beta);
      if (!(finite && P_star >= *lo && P_star <= *hi)) {
        f.valid = false;
        char buf[96];
        std::snprintf(buf, sizeof buf, "the fitted crossover lies outside the data (P* = %.1e)", P_star);
        out.message = buf;
      }
    }
    gsl_matrix_free(cov);
    ok = f.valid && (!out.valid || f.chi2 < out.chi2);
    if (ok) out = f;
  }
  gsl_multifit_nlinear_free(w);
  return ok;
}

}  // namespace

double scaling_form(double P, double G0, double b, double chi, double c, double beta) {
  const double u = std::pow(P, chi);
  if (!(c > 0)) return G0 + b * u;
  return G0 + b * u / (1 + c * std::pow(P, chi - beta));
}

ScalingFit fit_scaling(const std::vector<double>& P, const std::vector<double>& G, bool crossover,
                       const std::vector<double>& G_err) {
  ScalingFit out;
  out.crossover = crossover;
  Data d;
  d.crossover = crossover;
  d.relative = G_err.size() != P.size();
  for (size_t i = 0; i < std::min(P.size(), G.size()); ++i) {
    if (!(std::isfinite(P[i]) && P[i] > 0 && std::isfinite(G[i]))) continue;
    const double s = d.relative ? std::abs(G[i]) : G_err[i];
    if (!(s > 0 && std::isfinite(s))) continue;
    d.P.push_back(P[i]);
    d.G.push_back(G[i]);
    d.w.push_back(1 / s);
  }
  out.n = static_cast<int>(d.P.size());
  const size_t p = crossover ? 5 : 3;
  if (d.P.size() <= p) {
    out.message = "too few points for the fit";
    return out;
  }
  // Starting values: G0 below the smallest G, (b, chi) from the log-log line of G - G0 over the
  // upper half of the pressures; for the crossover form beta = 0.5 and several c.
  std::vector<size_t> order(d.P.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return d.P[a] < d.P[b]; });
  const double G0_start = 0.9 * d.G[order.front()];
  std::vector<double> lx, ly;
  for (size_t k = order.size() / 2; k < order.size(); ++k) {
    const double y = d.G[order[k]] - G0_start;
    if (y > 0) {
      lx.push_back(std::log(d.P[order[k]]));
      ly.push_back(std::log(y));
    }
  }
  const LinearFit line = linear_fit(lx, ly);
  const double chi0 = line.valid ? std::clamp(line.slope, 0.05, 3.0) : 0.5;
  const double lb0 = line.valid ? line.intercept : std::log(std::abs(d.G[order.back()]) + 1e-300);
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  if (!crossover) {
    run(d, {G0_start, lb0, chi0}, out);
  } else {
    // The crossover pressure P* = c^(-1 / (chi - beta)) may lie anywhere in the data: a grid of
    // starts in (c, chi, beta), b such that the high-P branch (b / c) P^beta starts near the data.
    for (double lc : {-4.0, 0.0, 4.0, 8.0, 12.0}) {
      for (double chi_s : {chi0, 0.9, 1.3}) {
        for (double delta_s : {0.2, 0.5, 0.8}) run(d, {G0_start, lb0 + lc, chi_s, lc, std::log(delta_s)}, out);
      }
    }
  }
  gsl_set_error_handler(old);
  if (!out.valid && out.message.empty()) out.message = "the fit did not converge";
  if (out.valid) out.message.clear();
  return out;
}

}  // namespace phigamma
