// result.hpp: the typed error of a rejected parameter, and Result<T> that carries a value or it.
#pragma once

#include <cassert>
#include <cstdint>
#include <string>
#include <utility>
#include <variant>

namespace spmscan {

/// What kind of refusal a ParamError is, set where the error is made. The daemon maps each kind
/// onto one JSON-RPC error code (daemon/rpc/error_code.cpp); nothing reads the message to decide.
enum class ErrorKind : std::uint8_t {
  kInvalid,  ///< the value lies outside its allowed range or set (the default)
  kRange,    ///< valid, but the drive it asks for leaves the voltage or compensable range
  kBusy,     ///< conflicts with what the engine is doing (a scan runs, the command queue is full)
  kFault,    ///< refused because a fault is latched: fault.reset first
};

/// Why a value was rejected: the field by name, the value given, and the range it must lie in.
struct ParamError {
  std::string field;    ///< name of the offending field, as in the loop parameter object
  std::string value;    ///< the rejected value, printed
  std::string allowed;  ///< the allowed range or set, in words
  std::string reason;   ///< optional extra explanation (empty when the range says it all)
  ErrorKind kind = ErrorKind::kInvalid;  ///< what kind of refusal (never derived from the text)

  /// One-line message: "field = value is out of range: allowed …".
  std::string message() const {
    std::string s = field + " = " + value + " is invalid: allowed " + allowed;
    if (!reason.empty()) s += " (" + reason + ")";
    return s;
  }
};

/// A value of type T, or the ParamError that prevented it.
template <class T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}           // NOLINT: implicit by design
  Result(ParamError error) : v_(std::move(error)) {}  // NOLINT: implicit by design

  bool ok() const { return v_.index() == 0; }      ///< true when a value is held
  explicit operator bool() const { return ok(); }  ///< same as ok()
  const T& value() const {
    assert(ok());
    return std::get<0>(v_);
  }  ///< the value (ok() only)
  T& value() {
    assert(ok());
    return std::get<0>(v_);
  }  ///< the value (ok() only)
  const ParamError& error() const {
    assert(!ok());
    return std::get<1>(v_);
  }                                                 ///< the error
  const T* operator->() const { return &value(); }  ///< member access to the value
  const T& operator*() const { return value(); }    ///< the value

 private:
  std::variant<T, ParamError> v_;
};

}  // namespace spmscan
