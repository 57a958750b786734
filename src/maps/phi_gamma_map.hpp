// P(phi, gamma) maps of one packing history (issue 5): the jamming line phi_J(gamma) traced at
// fixed pressure P_0, then a compression at fixed gamma from the line at every grid strain.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "continuation/records.hpp"
#include "model/packing.hpp"

namespace phigamma {

struct MapConfig {
  std::string name = "map";
  int N = 6;
  double R = 2.0;
  std::uint64_t seed = 1;
  double P0 = 1e-7;        ///< pressure of the jamming line [epsilon/sigma_s^2]
  double gamma_max = 1.0;  ///< the line is traced over [0, gamma_max]
  int n_gamma = 401, n_phi = 401;
  /// Packing-fraction range of the grid; NaN: from the jamming line, [min phi_J - phi_below,
  /// max phi_J + phi_above].
  double phi_min = std::numeric_limits<double>::quiet_NaN();
  double phi_max = std::numeric_limits<double>::quiet_NaN();
  double phi_below = 0.005, phi_above = 0.04;
  /// "continuation", or brute force from the previous grid point: "brute_force" (affine step,
  /// FIRE, Newton) or "brute_force_fire" (affine step, FIRE alone to max |force| < 1e-14: the
  /// paper's way).
  std::string method = "continuation";
  int threads = 0;                      ///< columns in parallel; 0: hardware concurrency
};

/// The jamming line: the fixed-P_0 path and the state on it at every grid gamma.
struct JammingLine {
  PathResult path;
  std::vector<double> gamma, phi;
  std::vector<int> family;        ///< index into path.families
  std::vector<Packing> states;
};

/// One grid column (fixed gamma): P and the network of the state at every grid phi.
struct MapColumn {
  Eigen::VectorXd P;                   ///< 0 below the jamming line, NaN where not computed
  std::vector<std::string> signature;  ///< "" where unjammed or not computed
  PathResult path;                     ///< the compression (continuation method only)
  std::string message;                 ///< why the column is incomplete ("" if complete)
  /// P at which the lowest-pressure family (the one on the jamming line) ends under compression:
  /// P at the first event of the column's path; NaN if it survives to phi_max or is unknown.
  double P_end() const {
    return path.events.empty() ? std::numeric_limits<double>::quiet_NaN() : path.events.front().P;
  }
};

struct PhiGammaMap {
  MapConfig config;
  Eigen::VectorXd phi, gamma;
  JammingLine line;
  std::vector<MapColumn> columns;  ///< one per grid gamma
  /// Families of the map: one per contact network met (jamming line first, then columns in
  /// order), with the samples of every path segment in that network; events of all paths with
  /// family indices into this list.
  PathResult merged;
  Eigen::MatrixXd P;                                         ///< n_gamma x n_phi
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic> family;  ///< -1 unjammed
};

/// The jamming line at P_0 from the configured seed (jammed at gamma = 0 by the paper protocol).
/// Throws std::runtime_error if the initial compression fails.
JammingLine trace_jamming_line(const MapConfig& cfg, const Eigen::VectorXd& gamma_grid,
                               const std::function<bool(double, int)>& observer = {});

/// Grid of phi for the configured range (or the range of the line).
Eigen::VectorXd phi_grid(const MapConfig& cfg, const JammingLine& line);

/// Column k: compress from the line's state at gamma_k through the grid phi.
MapColumn compute_column(const MapConfig& cfg, const JammingLine& line, int k, const Eigen::VectorXd& phi);

/// Reduce a column to what the map keeps of it (and what its checkpoint stores): the two end
/// samples of each family, without start or sample states, and events without their before /
/// after packings. The grid values are in MapColumn::P; every grid sample and event state of a
/// 401 x 401 map would make its file ~30 MB, and writing them to the checkpoints took half as
/// long as computing the columns.
void compact_column(MapColumn& c);

/// Compute the columns k with todo[k] on cfg.threads threads; `done(k, column)` is called for
/// each finished column, one call at a time (in completion order); returning false stops the
/// run after the columns in flight.
void compute_columns(const MapConfig& cfg, const JammingLine& line, const Eigen::VectorXd& phi,
                     const std::vector<char>& todo,
                     const std::function<bool(int, MapColumn&&)>& done);

/// Assemble the map from the line and the finished columns (merging families by signature).
PhiGammaMap assemble_map(const MapConfig& cfg, const Eigen::VectorXd& phi, const Eigen::VectorXd& gamma,
                         JammingLine line, std::vector<MapColumn> columns);

}  // namespace phigamma
