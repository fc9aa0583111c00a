// fields.hpp: reading a JSON object field by field — types, ranges and unknown keys, by JSON path.
#pragma once

#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/result.hpp"

namespace spmscan::config {

/// Thrown by Fields when a value is refused; parse() and the API methods catch it at their top
/// and turn it into a Result or an RpcError (non-RT code only).
struct FieldError {
  ParamError error;  ///< field = JSON path ("/engine/sample_rate_hz"), value, allowed range
};

/// Throws FieldError{path, value as JSON, allowed, reason}.
[[noreturn]] void refuse(const std::string& path, const nlohmann::json& value,
                         const std::string& allowed, const std::string& reason = {});

/// `path` + "/" + key, the key escaped as RFC 6901 demands.
std::string child_path(const std::string& path, const std::string& key);

/// An error whose field is a dotted lib/engine name under `prefix` ("limits.x.max_V" under
/// "limits") renamed to the JSON pointer of that member under `path` ("" → "/x/max_V"): the one
/// place where the engine's field names meet the JSON's. Other fields are left as they are.
ParamError at_pointer(ParamError e, const std::string& prefix, const std::string& path);

/// The members of one JSON object. Each reader writes its output only when the key is present
/// (so partial updates keep the other values) and throws FieldError naming the key's JSON path,
/// the value and the allowed range on a wrong type or value. finish() refuses keys no reader
/// asked for.
class Fields {
 public:
  /// The object `j` found at `path` ("" is the root); throws unless it is an object. A null
  /// `j` counts as the empty object when `null_is_empty` (JSON-RPC params may be omitted).
  Fields(const nlohmann::json& j, std::string path, bool null_is_empty = false);

  /// True when the key is present (and marks it known).
  bool has(const std::string& key);
  /// The member's JSON path.
  std::string path(const std::string& key) const { return child_path(path_, key); }
  /// The member, or nullptr when absent (marks the key known).
  const nlohmann::json* get(const std::string& key);

  /// A finite number in [lo, hi]; `unit` is appended to the allowed range ("Hz").
  void number(const std::string& key, double& out, double lo, double hi,
              const std::string& unit = {});
  /// A finite number with lo < value ≤ hi.
  void positive(const std::string& key, double& out, double hi, const std::string& unit = {});
  /// An integer in [lo, hi] (a float with no fraction counts).
  void integer(const std::string& key, int& out, int lo, int hi);
  /// A non-negative integer in [lo, hi].
  void size(const std::string& key, std::size_t& out, std::size_t lo, std::size_t hi);
  /// true or false.
  void boolean(const std::string& key, bool& out);
  /// A string; when `allowed` is not empty, one of those.
  void string(const std::string& key, std::string& out,
              const std::vector<std::string>& allowed = {});
  /// A member that is an object (nullptr when absent); throws when it is another type.
  const nlohmann::json* object(const std::string& key);

  /// Throws for the first key no reader asked for ("unknown key"), listing the known ones.
  void finish() const;

 private:
  const nlohmann::json* j_;
  std::string path_;
  std::set<std::string> known_;
  std::vector<std::string> order_;  // known keys in the order asked, for the message
};

/// The value of a required key: throws "(missing)" naming its path when absent.
const nlohmann::json& required(Fields& f, const std::string& key, const std::string& allowed);

/// Joins names as "a, b, c" (for allowed sets).
std::string join(const std::vector<std::string>& names, const std::string& sep = ", ");

}  // namespace spmscan::config
