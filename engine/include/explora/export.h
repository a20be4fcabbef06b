// Exports of a stored trial in the formats other tools read (docs/exports.md): occupancy maps as
// map_server's map.yaml + PGM, trajectories as TUM files (evo), the landmark map as CSV and the
// final pose/landmark graph as g2o.
#pragma once

#include <string>
#include <vector>

#include "explora/store.h"

namespace explora {

/// The formats `explora export --format` accepts.
inline const std::vector<std::string> kExportFormats = {"ros-map", "tum", "csv", "g2o"};

/// Writes one trial in one format into `dir` (created if missing); returns the files written.
/// Throws InputError for an unknown trial or format, or a directory that cannot be written.
///  - ros-map: true_map.{yaml,pgm} (the simulator's truth raster) and estimated_map.{yaml,pgm}
///    (the last stored grid snapshot);
///  - tum: robot<N>_true.tum and robot<N>_estimated.tum, one line per recorded step;
///  - csv: landmarks.csv, the back end's final landmark estimates;
///  - g2o: graph.g2o, VERTEX_SE2 per robot per step, EDGE_SE2 between consecutive poses, VERTEX_XY
///    per landmark and EDGE_SE2_XY from the nearest final robot pose to each landmark.
std::vector<std::string> export_trial(const Store& store, const std::string& trial_id, const std::string& format,
                                      const std::string& dir);

}  // namespace explora
