// Map configuration (JSON), map files and the checkpoints that let a map run resume
// (FORMATS.md, "Map file").
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "io/provenance.hpp"
#include "maps/phi_gamma_map.hpp"

namespace phigamma {

/// Read a map recipe (maps/*.json). Keys: name, N, R, seed, P0, gamma_max, n_gamma, n_phi,
/// phi_min, phi_max (or phi_below, phi_above), method ("continuation" | "brute_force"),
/// threads. Unknown keys and invalid values throw std::runtime_error naming the key.
MapConfig read_map_config(const std::string& path);
nlohmann::ordered_json to_json(const MapConfig& cfg);

/// The map file: /grid/phi, /grid/gamma, /P, /family, /jamming_line (gamma, phi, family, x, y,
/// theta, L, sigma, half_length and the packing attributes), /families, /events (states for the
/// events of the jamming line only, `has_state` flags them), /config (JSON string attribute
/// `json`), /columns/message (why a column is incomplete, "" if complete), /columns/P_end (see
/// MapColumn::P_end); provenance on the
/// root. Written atomically.
void write_map_file(const std::string& path, const PhiGammaMap& map, const Provenance& prov);

/// Checkpoints of an interrupted run: the jamming line and each finished column, each written
/// atomically into `dir`. The config JSON is stored with the line and checked on resume.
std::string line_checkpoint_path(const std::string& dir);
std::string column_checkpoint_path(const std::string& dir, int k);
void write_line_checkpoint(const std::string& path, const JammingLine& line, const std::string& config_json);
/// Throws std::runtime_error if the checkpoint was made with another configuration.
JammingLine read_line_checkpoint(const std::string& path, const std::string& config_json);
void write_column_checkpoint(const std::string& path, const MapColumn& c);
MapColumn read_column_checkpoint(const std::string& path);

}  // namespace phigamma
