#pragma once
// A sweep's results folder: one JSON file per point (points/KEY.json, so a resumed sweep skips
// what is done), gathered into results.json and results.csv, and the Pareto front of resources
// (the larger of the ALM and M20K shares of the device) against the modelled input rate.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "sweep/sweep_file.hpp"

namespace threefold::sweep {

std::filesystem::path point_file(const std::filesystem::path& out_dir, const std::string& key);

// The point's stored result, when a run wrote one for exactly this point.
std::optional<nlohmann::json> stored_result(const std::filesystem::path& out_dir,
                                            const SweepSpec& spec, const SweepPoint& point);
// Written whole or not at all (a temporary file renamed), so a killed run leaves no half file.
void store_result(const std::filesystem::path& out_dir, const nlohmann::json& result);

// The share of the device a point takes: max(ALM share, M20K share).
double resource_share(const nlohmann::json& result);

// Indices of the points on the Pareto front (no other point as small and as fast, one of them
// strictly), among those that ran, match the reference and fit the device; by resource share.
std::vector<size_t> pareto_front(const std::vector<nlohmann::json>& results);

// results.json: {"spec", "points": [...], "pareto": [indices]}; results.csv: one row per point,
// every parameter a column.
void write_results(const std::filesystem::path& out_dir, const SweepSpec& spec,
                   const std::vector<nlohmann::json>& results, const std::vector<size_t>& front);

}  // namespace threefold::sweep
