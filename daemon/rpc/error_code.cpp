// error_code.cpp: the one map from a refusal's ErrorKind onto its JSON-RPC error code.
#include "rpc/error_code.hpp"

#include "rpc/server.hpp"

namespace spmscan::rpc {

int code_of(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kInvalid:
      return code::kInvalidParams;
    case ErrorKind::kRange:
      return code::kRange;
    case ErrorKind::kBusy:
      return code::kBusy;
    case ErrorKind::kFault:
      return code::kFault;
  }
  return code::kInvalidParams;  // not reached: -Wswitch names a kind left out above
}

}  // namespace spmscan::rpc
