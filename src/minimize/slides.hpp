// Getting FIRE along very flat valleys: line searches between chunks of FIRE that did not converge.
#pragma once

#include <functional>

#include <Eigen/Core>

#include "minimize/fire.hpp"

namespace phigamma {

/// Dense Hessian of the objective at q (an empty function: not available, e.g. at large N).
using DenseHessian = std::function<Eigen::MatrixXd(const Eigen::VectorXd& q)>;

/// Largest number of degrees of freedom for which relax() offers the dense Hessian to the slides.
/// Its eigendecomposition runs once per 20 000 FIRE steps: 0.016 s at 192 dof and 0.11 s at 384
/// (N = 64 and 128 circulo-lines), against ~0.5-1 s for the chunk; 0.84 s at 768.
inline constexpr int kSoftSlideDofLimit = 400;

/// Along a very flat, slightly tilted valley (a near-zero mode such as a rod sliding on a flank)
/// FIRE needs ~sqrt(distance / force) time to slide; one expanding line search along the force
/// covers that distance at once. Returns whether the energy went down.
bool slide_along_force(Eigen::VectorXd& q, const GradientObjective& f);

/// The same along the soft modes only: the line search follows minus the gradient's projection
/// on the eigenvectors of H with eigenvalue below soft * max |eigenvalue| (near a jammed state at
/// low pressure those carry the residual force while the stiff modes hold FIRE's step; along the
/// full force the stiff residual stops the search after a tiny step). Steps grow by 1.5 up to 1
/// and end with a parabolic refinement. Returns whether the energy went down.
bool slide_along_soft_modes(Eigen::VectorXd& q, const GradientObjective& f, const Eigen::MatrixXd& H,
                            double soft = 1e-8);

/// FIRE in chunks of at most 20 000 iterations; after a chunk that did not converge, a slide
/// along the soft modes (when a Hessian is given and that slide lowers the energy), else along
/// the force. A run that converges within its first chunk is plain FIRE.
FireResult fire_with_slides(const GradientObjective& f, Eigen::VectorXd& q, const Eigen::VectorXd& inv_m,
                            const FireOptions& fo, const DenseHessian& hessian = {});

}  // namespace phigamma
