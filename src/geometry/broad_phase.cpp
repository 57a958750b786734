// CGAL box-intersection broad phase for periodic Lees-Edwards boxes (the only CGAL TU of this kind).
#include <algorithm>
#include <cmath>

#include <CGAL/Box_intersection_d/Box_with_info_d.h>
#include <CGAL/box_intersection_d.h>

#include "geometry/pair_images.hpp"

namespace phigamma {
namespace {

struct GhostInfo {
  int particle;
  int m1, m2;  // lattice shift of the ghost relative to the wrapped particle (box basis)
};
using CgalBox = CGAL::Box_intersection_d::Box_with_info_d<double, 2, GhostInfo>;

CgalBox make_box(const Eigen::Vector2d& c, double h, GhostInfo info) {
  double lo[2] = {c.x() - h, c.y() - h};
  double hi[2] = {c.x() + h, c.y() + h};
  return CgalBox(lo, hi, info);
}

}  // namespace

std::vector<PairImage> broad_phase_pair_images(const Box& box,
                                               const std::vector<Eigen::Vector2d>& centres,
                                               const Eigen::VectorXd& reach, double skin) {
  const int n = static_cast<int>(centres.size());
  if (n == 0) return {};
  // Work in the reduced basis (|gamma'| <= 1/2: same lattice, compact primary cell) and convert
  // shifts back to the box basis at the end: b2 = a2 - k a1, so (M1, M2) -> (M1 - k M2, M2).
  const int k_red = static_cast<int>(std::lround(box.gamma));
  const Box red{box.L, box.gamma - k_red};
  // Wrap into the primary cell; remember the offsets to express shifts for the unwrapped centres.
  std::vector<Eigen::Vector2d> wrapped(n);
  std::vector<Eigen::Vector2i> offset(n);
  for (int k = 0; k < n; ++k) {
    offset[k] = red.cell_of(centres[k]);
    wrapped[k] = centres[k] - red.shift(offset[k].x(), offset[k].y());
  }
  // Half-width of each axis-aligned box: a pair can interact only if |d| < h_i + h_j.
  Eigen::VectorXd h = reach.array() + 0.5 * skin;
  const double hmax = h.maxCoeff();

  std::vector<CgalBox> primaries;
  primaries.reserve(n);
  double xmin = 1e300, xmax = -1e300;
  for (int k = 0; k < n; ++k) {
    primaries.push_back(make_box(wrapped[k], h[k], {k, 0, 0}));
    xmin = std::min(xmin, wrapped[k].x() - h[k]);
    xmax = std::max(xmax, wrapped[k].x() + h[k]);
  }
  const double ymin = -hmax, ymax = box.L + hmax;
  // Ghosts: every image whose box can reach the region covered by the primaries.
  const int K = static_cast<int>(std::ceil(2.0 * hmax / box.L)) + 1;
  std::vector<CgalBox> images;
  for (int k = 0; k < n; ++k) {
    for (int n2 = -K; n2 <= K; ++n2) {
      for (int n1 = -K - 2; n1 <= K + 2; ++n1) {
        const Eigen::Vector2d c = wrapped[k] + red.shift(n1, n2);
        if (c.x() + h[k] < xmin - hmax || c.x() - h[k] > xmax + hmax) continue;
        if (c.y() + h[k] < ymin - hmax || c.y() - h[k] > ymax + hmax) continue;
        images.push_back(make_box(c, h[k], {k, n1, n2}));
      }
    }
  }

  std::vector<PairImage> out;
  auto report = [&](const CgalBox& a, const CgalBox& b) {
    const int i = a.info().particle, j = b.info().particle;
    int m1 = b.info().m1, m2 = b.info().m2;  // d = wrapped_j + t - wrapped_i (reduced basis)
    if (i == j && m1 == 0 && m2 == 0) return;
    const Eigen::Vector2d d = wrapped[j] + red.shift(m1, m2) - wrapped[i];
    const double cut = reach[i] + reach[j] + skin;
    if (d.squaredNorm() >= cut * cut) return;
    // Express the shift for the unwrapped centres: wrapped_k = r_k - shift(offset_k).
    m1 += offset[i].x() - offset[j].x();
    m2 += offset[i].y() - offset[j].y();
    m1 -= k_red * m2;  // to the box basis
    if (i < j) {
      out.push_back({i, j, {m1, m2}});
    } else if (i > j) {
      out.push_back({j, i, {-m1, -m2}});
    } else if (m2 > 0 || (m2 == 0 && m1 > 0)) {
      out.push_back({i, i, {m1, m2}});
    }
  };
  CGAL::box_intersection_d(primaries.begin(), primaries.end(), images.begin(), images.end(), report);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace phigamma
