// json_guard.hpp: the one safe parse of every JSON text spmscan reads (bounded depth, typed
// errors).
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

#include <nlohmann/json.hpp>

namespace spmscan::schema {

/// The deepest nesting of arrays and objects any JSON text may have (a top-level object is depth
/// 1). The deepest legitimate documents — a config profile holding a composite loop of family
/// parts, or a batch of such requests — stay below 16; 64 leaves room and keeps every recursive
/// walk of the DOM (copy, dump, compare) far from the stack's end.
inline constexpr std::size_t kMaxJsonDepth = 64;

/// Why a text was refused.
enum class JsonErrorKind {
  kSyntax,          ///< not JSON (RFC 8259): a stray character, a truncated text…
  kTooDeep,         ///< arrays and objects nested deeper than JsonLimits::max_depth
  kNumberOverflow,  ///< a number beyond the range of a double (1e400, a 309-digit integer)
  kNulByte,         ///< a NUL byte (it would silently end the text)
  kInvalidUtf8,     ///< a byte sequence that is not UTF-8
  kDuplicateKey,    ///< an object names the same key twice
  kTooLarge,        ///< the text is longer than JsonLimits::max_bytes (or memory ran out)
};

/// The kind's name as a token: "syntax", "too_deep", "number_overflow", "nul_byte",
/// "invalid_utf8", "duplicate_key", "too_large" (the data.kind of the API's parse errors).
const char* json_error_kind_name(JsonErrorKind kind);

/// What a text may be.
struct JsonLimits {
  std::size_t max_depth = kMaxJsonDepth;                            ///< deepest nesting allowed
  std::size_t max_bytes = std::numeric_limits<std::size_t>::max();  ///< longest text allowed
  bool reject_duplicate_keys = true;  ///< false keeps the last of equal keys (nlohmann's default)
};

/// A refused text: the kind, the byte offset (0-based) where it was found, and a message naming
/// both, e.g. "number overflow at byte 12: 1e400 is beyond ±1.8e308".
struct JsonError {
  JsonErrorKind kind = JsonErrorKind::kSyntax;
  std::size_t offset = 0;
  std::string message;
};

/// The parsed value, or the JsonError that prevented it.
class JsonResult {
 public:
  JsonResult(nlohmann::json value) : v_(std::move(value)) {}  // NOLINT: implicit by design
  JsonResult(JsonError error) : v_(std::move(error)) {}       // NOLINT: implicit by design

  bool ok() const { return v_.index() == 0; }                      ///< true when a value is held
  explicit operator bool() const { return ok(); }                  ///< same as ok()
  nlohmann::json& value() { return std::get<0>(v_); }              ///< the value (ok() only)
  const nlohmann::json& value() const { return std::get<0>(v_); }  ///< the value (ok() only)
  const JsonError& error() const { return std::get<1>(v_); }       ///< the error (!ok() only)

 private:
  std::variant<nlohmann::json, JsonError> v_;
};

/// Parses `text` as one JSON value (surrounding whitespace allowed). Never throws a JSON
/// exception and never recurses on the input: the size, NUL bytes and UTF-8 are checked first,
/// then an iterative SAX parse refuses nesting deeper than the limit before building it,
/// overflowing numbers and duplicate keys. Integers are kept exactly from −2⁶³ to 2⁶⁴−1.
JsonResult parse_json(std::string_view text, const JsonLimits& limits = {});

}  // namespace spmscan::schema
