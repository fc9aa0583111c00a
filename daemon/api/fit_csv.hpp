// fit_csv.hpp: model.fit's points from a CSV file of the data directory.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "api/data_dir.hpp"

namespace spmscan::api {

/// The points of a fit: drive (V) and displacement (nm), in time order.
struct FitPoints {
  std::vector<double> drive_V;
  std::vector<double> displacement_nm;
};

/// Most points model.fit takes (inline arrays or CSV rows): bounds a fit's time on the worker.
inline constexpr std::size_t kMaxFitPoints = 200000;

/// The largest CSV file model.fit reads (bytes): 200 000 points of two 20-digit numbers.
inline constexpr std::size_t kMaxFitCsvBytes = 64u << 20;

/// Reads `client_path` (relative to the data directory, or absolute inside it; DataDir refuses
/// anything outside) as lines "drive_V,displacement_nm" (comma, semicolon, tab or spaces
/// between; a first line that is not numeric is a header; '#' starts a comment), at most
/// `max_points` lines. Throws config::FieldError naming `field` (e.g. "/csv"), or `field`:line
/// for a bad line.
FitPoints read_fit_csv(const DataDir& dir, const std::string& client_path, const std::string& field,
                       std::size_t max_points);

}  // namespace spmscan::api
