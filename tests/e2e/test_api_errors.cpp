// test_api_errors.cpp: bad requests over the real socket get the right JSON-RPC error, naming the
// field, and change nothing.
#include "daemon_fixture.hpp"

namespace spmscan::e2e {
namespace {

class ApiErrorTest : public DaemonTest {
 protected:
  void SetUp() override {
    DaemonTest::SetUp();
    ASSERT_TRUE(start());
    frame_ = ok("scan.frame.get");
    model_ = ok("model.get");
    ASSERT_TRUE(frame_.is_object());
    ASSERT_TRUE(model_.is_object());
  }

  // Neither the frame nor the model moved.
  void expect_unchanged(const std::string& what) {
    EXPECT_EQ(ok("scan.frame.get"), frame_) << "after " << what;
    EXPECT_EQ(ok("model.get"), model_) << "after " << what;
  }

  // A refused call: `code`, and every one of `parts` in the message.
  void expect_refused(const std::string& method, const json& params, int code,
                      const std::vector<std::string>& parts) {
    const json e = refused(method, params);
    EXPECT_EQ(e.value("code", 0), code) << method << " " << params.dump() << " → " << e.dump();
    const std::string message = e.value("message", "");
    for (const auto& p : parts)
      EXPECT_NE(message.find(p), std::string::npos)
          << "'" << p << "' not in the message of " << method << " " << params.dump() << ": "
          << message;
    expect_unchanged(method + " " + params.dump());
  }

  json frame_, model_;
};

TEST_F(ApiErrorTest, MalformedJsonIsAParseErrorWithANullId) {
  const auto reply = [&](const std::string& line) {
    EXPECT_TRUE(client_.send_line(line));
    const auto l = client_.read_line(10s);
    EXPECT_TRUE(l.has_value()) << client_.error();
    return json::parse(l.value_or("null"), nullptr, false);
  };
  for (const std::string line : {"{\"jsonrpc\": \"2.0\", \"id\": 1, \"method\": ", "not json",
                                 "{\"jsonrpc\": \"2.0\", \"id\": 1, \"method\": \"status.get\"]"}) {
    const json r = reply(line);
    ASSERT_TRUE(r.is_object()) << line;
    EXPECT_EQ(r.value("jsonrpc", ""), "2.0");
    EXPECT_TRUE(r.contains("id") && r["id"].is_null()) << r.dump();
    EXPECT_EQ(r["error"].value("code", 0), -32700) << r.dump();
  }
  // The connection survives a parse error.
  expect_unchanged("malformed lines");
}

TEST_F(ApiErrorTest, InvalidRequestsAndUnknownMethods) {
  const json no_method = client_.exchange(R"({"jsonrpc": "2.0", "id": 7})", 7);
  EXPECT_EQ(no_method["error"].value("code", 0), -32600) << no_method.dump();
  const json bad_version =
      client_.exchange(R"({"jsonrpc": "1.0", "id": 8, "method": "status.get"})", 8);
  EXPECT_EQ(bad_version["error"].value("code", 0), -32600) << bad_version.dump();
  const json number_method = client_.exchange(R"({"jsonrpc": "2.0", "id": 9, "method": 5})", 9);
  EXPECT_EQ(number_method["error"].value("code", 0), -32600) << number_method.dump();
  expect_refused("scan.frobnicate", json::object(), -32601, {"scan.frobnicate"});
}

TEST_F(ApiErrorTest, WrongTypesNameTheField) {
  expect_refused("scan.frame.set", {{"lines", "many"}}, -32602, {"lines"});
  expect_refused("scan.frame.set", {{"size_x_nm", true}}, -32602, {"size_x_nm"});
  expect_refused("scan.frame.set", {{"angle_deg", {{"deg", 3}}}}, -32602, {"angle_deg"});
  expect_refused("scan.frame.set", json::array({1, 2}), -32602, {});
  expect_refused("model.set", {{"hce_enabled", "yes"}}, -32602, {"hce_enabled"});
  expect_refused("model.set", {{"x", {{"a", "wide"}}}}, -32602, {"/x/a"});
}

TEST_F(ApiErrorTest, OutOfRangeValuesNameTheFieldAndTheRange) {
  expect_refused("scan.frame.set", {{"lines", 0}}, -32602, {"lines", "65536"});
  expect_refused("scan.frame.set", {{"pixels_per_line", 70000}}, -32602, {"pixels_per_line"});
  expect_refused("scan.frame.set", {{"overscan", 1.5}}, -32602, {"overscan"});
  expect_refused("scan.frame.set", {{"line_rate_hz", -2}}, -32602, {"line_rate_hz"});
  expect_refused("scan.frame.set", {{"angle_deg", 400}}, -32602, {"angle_deg"});
  expect_refused("scan.frame.set", {{"no_such_field", 1}}, -32602, {"no_such_field"});
  expect_refused("model.set", {{"minor_split_exponent", 9}}, -32602, {"minor_split_exponent"});
  // Valid fields, but a frame beyond the axes' compensable range (±953.9 nm): a range error
  // naming the frame and the range.
  expect_refused("scan.frame.set", {{"size_x_nm", 4000}}, -32003, {"frame", "953.9"});
  // A request mixing a good and a bad field changes neither.
  expect_refused("scan.frame.set", {{"lines", 32}, {"overscan", -1}}, -32602, {"overscan"});
}

}  // namespace
}  // namespace spmscan::e2e
