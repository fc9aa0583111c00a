// error_code.hpp: the one map from a refusal's ErrorKind onto its JSON-RPC error code.
#pragma once

#include "model/result.hpp"

namespace spmscan::rpc {

/// The JSON-RPC error code of a refusal of kind `kind` (docs/api.md, "Errors"): kInvalid →
/// kInvalidParams, kRange → kRange, kBusy → kBusy, kFault → kFault.
int code_of(ErrorKind kind);

}  // namespace spmscan::rpc
