// The observables of one packing as reported by `phigamma eval` (FORMATS.md).
#pragma once

#include <Eigen/Core>

#include "mechanics/rattlers.hpp"
#include "model/contact_network.hpp"
#include "model/packing.hpp"

namespace phigamma {

struct StateSummary {
  int N = 0;
  Shape shape = Shape::disk;
  double phi = 0, gamma = 0;
  double U = 0;              ///< [epsilon]
  double P = 0;              ///< pressure, MODEL.md 7 [epsilon/sigma_s^2]
  double Sigma = 0;          ///< shear stress (1/A) dU/dgamma
  Eigen::Matrix2d stress;    ///< Love tensor S (pressure-positive)
  double max_force = 0;      ///< max |dU/dx|, |dU/dy| [epsilon/sigma_s]
  double max_torque = 0;     ///< max |dU/dtheta| [epsilon]
  ContactCounts contacts;
  int rattlers = 0;
  int sliders = 0;
  int crossed_segments = 0;  ///< pair images with intersecting segments (0 for a valid packing)
};

StateSummary summarize(const Packing& p);

}  // namespace phigamma
