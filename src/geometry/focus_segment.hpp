// Distance of one focus of particle B to the segment of particle A, with its first and second
// derivatives in the local variables zeta = (d_x, d_y, theta_A, theta_B) (MODEL.md section 4).
#pragma once

#include <Eigen/Core>

namespace phigamma {

using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;

/// How the projection s of the focus onto segment A is determined.
enum class Projection : signed char {
  automatic = 0,  ///< s = clamp(s*, -l_A, l_A): interior iff |s*| < l_A (strict), MODEL.md section 4
  interior = 1,   ///< frozen interior ("end-middle"): s = s* even beyond the segment (continuation)
  clamped = 2,    ///< frozen clamped ("end-end") at the end `end` of A: s = end * l_A
};

/// Geometry of one term T(A, B, a): focus e = r_B + a l_B u_B against the segment r_A + s u_A.
struct FocusSegment {
  double s_star = 0;  ///< unclamped projection (w . u_A) [sigma_s]
  double s = 0;       ///< projection used [sigma_s]
  bool interior = false;
  int end = 0;            ///< for clamped terms, which end of A (+1/-1); 0 for interior
  Eigen::Vector2d rvec;   ///< w - s u_A (from the point on A to the focus)
  double r = 0;           ///< |rvec| [sigma_s]
  Eigen::Vector2d n;      ///< rvec / r
  Vec4 grad;              ///< dr/dzeta
  Mat4 hess;              ///< d2r/dzeta2 (only if requested)
};

/// Evaluate the term geometry. d = r_B - r_A (imaged), u_A = (cos theta_A, sin theta_A) and u_B the
/// unit axes, a = +/-1 selects the focus of B, l_A, l_B are the half-lengths (0 for disks, which
/// gives the plain centre distance). For Projection::clamped, `end` (+1/-1) selects the end of A.
/// The interior Hessian uses the closed form of MODEL.md (the difference form loses eps_mach / r^2).
FocusSegment focus_segment(const Eigen::Vector2d& d, const Eigen::Vector2d& u_A,
                           const Eigen::Vector2d& u_B, double l_A, double l_B, int a, Projection mode,
                           int end, bool want_hessian);
/// The same into g (every field the mode sets is written; the Hessian only if requested).
void focus_segment(const Eigen::Vector2d& d, const Eigen::Vector2d& u_A, const Eigen::Vector2d& u_B, double l_A,
                   double l_B, int a, Projection mode, int end, bool want_hessian, FocusSegment& g);
/// Convenience form taking the angles theta_A, theta_B [rad].
FocusSegment focus_segment(const Eigen::Vector2d& d, double theta_A, double theta_B, double l_A,
                           double l_B, int a, Projection mode, int end, bool want_hessian);

}  // namespace phigamma
