// persistence.hpp: the tunables the API changed, kept in <state_dir>/tunables.json (atomic writes).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/result.hpp"

namespace spmscan::api {

/// The overrides of the config's defaults made through the API, one JSON section each ("frame",
/// "mode", "window", "drift", "model", "hce_enabled", "profile", "profiles", "limits"), in the
/// same form as the methods' replies. Every change is written to disk at once: a temporary
/// file in the same directory, fsync, rename, fsync of the directory.
class Persistence {
 public:
  /// The store in `state_dir` (created on the first save when missing).
  explicit Persistence(std::string state_dir);

  /// Reads the file into memory. A missing file is no overrides; an unreadable or corrupt one
  /// is renamed to tunables.json.bad, reported in `warnings` and ignored.
  void load(std::vector<std::string>* warnings);

  /// The tunables in `text` (the content of tunables.json): one JSON object, read by the safe
  /// parse (schema::parse_json: bounded depth, finite numbers, unique keys, UTF-8). Pure: no
  /// I/O; the error's reason names the problem and its byte.
  static Result<nlohmann::json> parse_text(std::string_view text);

  /// The overrides in memory (an object; empty when none).
  const nlohmann::json& tunables() const { return tunables_; }
  /// True when `section` is overridden.
  bool has(const std::string& section) const { return tunables_.contains(section); }

  /// Replaces the overrides and writes them; on a write error the memory is left unchanged.
  Result<bool> save(nlohmann::json tunables);
  /// Applies a JSON merge patch (RFC 7386: a null member removes that key) and writes (see
  /// save()); e.g. {"frame": {…}} sets the frame, {"profiles": {"cold": null}} drops a profile.
  Result<bool> merge(const nlohmann::json& patch);
  /// Drops every override and removes the file.
  Result<bool> reset();

  const std::string& path() const { return path_; }  ///< <state_dir>/tunables.json
  const std::string& dir() const { return dir_; }    ///< the state directory

 private:
  std::string dir_;
  std::string path_;
  nlohmann::json tunables_ = nlohmann::json::object();
};

}  // namespace spmscan::api
