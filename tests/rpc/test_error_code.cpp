// test_error_code.cpp: the one map from ErrorKind onto the documented JSON-RPC codes (docs/api.md).
#include <gtest/gtest.h>

#include "rpc/error_code.hpp"
#include "rpc/server.hpp"

namespace spmscan::rpc {
namespace {

// The numbers are the wire protocol: written out, not taken from code::, so that a change of
// either the map or the constants fails here.
TEST(ErrorCode, EachKindHasItsDocumentedCode) {
  EXPECT_EQ(code_of(ErrorKind::kInvalid), -32602);
  EXPECT_EQ(code_of(ErrorKind::kBusy), -32001);
  EXPECT_EQ(code_of(ErrorKind::kFault), -32002);
  EXPECT_EQ(code_of(ErrorKind::kRange), -32003);
}

TEST(ErrorCode, ToRpcErrorTakesTheCodeFromTheKindNotTheText) {
  // A message that reads like a state conflict stays invalid unless its kind says otherwise.
  ParamError e{"state", "fault", "idle", "changed"};
  EXPECT_EQ(to_rpc_error(e).code, code::kInvalidParams);
  e.kind = ErrorKind::kFault;
  const RpcError r = to_rpc_error(e);
  EXPECT_EQ(r.code, code::kFault);
  EXPECT_EQ(r.message, e.message());
  EXPECT_EQ(r.data["field"], "state");
  EXPECT_EQ(ParamError{}.kind, ErrorKind::kInvalid);
}

}  // namespace
}  // namespace spmscan::rpc
