// Ensemble recipes (JSON), per-seed files and the ensemble file (README "Ensemble file").
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "ensemble/ensemble_statistics.hpp"
#include "ensemble/seed_run.hpp"
#include "io/provenance.hpp"

namespace phigamma {

/// Read an ensemble recipe. Keys: name, N, R, seed_first, n_seeds, P0, P_max, n_pressures,
/// max_step, threads, comment. Unknown keys and invalid values throw std::runtime_error.
EnsembleConfig read_ensemble_config(const std::string& path);
nlohmann::ordered_json to_json(const EnsembleConfig& cfg);
/// The part of the configuration a seed's result depends on (N, R, P0, P_max, n_pressures,
/// max_step), as JSON text: seed files made with another one are refused on resume.
std::string seed_physics_key(const EnsembleConfig& cfg);

/// The file of one finished seed in the seed directory `dir`: dir/seed_<seed, 8 digits>.h5.
std::string seed_file_path(const std::string& dir, std::uint64_t seed);
/// Written atomically (a killed run leaves no partial seed file).
void write_seed_file(const std::string& path, const SeedResult& r, const std::string& physics_key,
                     const Provenance& prov);
/// Throws std::runtime_error if the file is malformed or was made with another physics key.
SeedResult read_seed_file(const std::string& path, const std::string& physics_key);

/// The ensemble file: /config (attribute json), /statistics (see EnsembleStatistics), and
/// /seeds/<seed>/ with each seed as in its seed file; provenance on the root. Written atomically.
void write_ensemble_file(const std::string& path, const EnsembleConfig& cfg, const std::vector<SeedResult>& seeds,
                         const EnsembleStatistics& stats, const Provenance& prov);
/// The seeds of an ensemble file, in the order stored (seed order).
std::vector<SeedResult> read_ensemble_seeds(const std::string& ensemble_file);

}  // namespace phigamma
