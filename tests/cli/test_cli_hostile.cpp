// test_cli_hostile.cpp: spmscan refuses hostile JSON in --params files, stdin and PARAMS_JSON with
// a usage error naming the problem and its byte (issue 10: never an abort or a stack overflow).
#include <string>

#include "cli_fixture.hpp"

namespace spmscan::testing_cli {
namespace {

using CliHostile = CliFixture;

TEST_F(CliHostile, ParamsFilesWithHostileJsonAreUsageErrors) {
  struct Case {
    std::string text, expected;
  };
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  for (const Case& c : {Case{R"({"a": 1e400})", "number overflow at byte 6: 1e400 is beyond"},
                        Case{R"({"a": 30, "a": 31})", "duplicate key at byte 10"},
                        Case{R"({"parts": )" + deep + "}", "nesting deeper than 64 levels"},
                        Case{std::string("{}") + '\0' + "{}", "NUL byte at byte 2"}}) {
    const fs::path p = write("loop.json", c.text);
    const Outcome r = run({"loop", "props", "--params", p.string()});
    EXPECT_EQ(r.exit_code, 2) << c.expected << ": " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    const Outcome s = run({"loop", "props", "--params", "-"}, c.text);  // stdin too
    EXPECT_EQ(s.exit_code, 2) << c.expected << ": " << s.err;
    EXPECT_NE(s.err.find(c.expected), std::string::npos) << s.err;
  }
}

TEST_F(CliHostile, ParamOptionWithAnOverflowingNumberIsAUsageError) {
  const Outcome r = run({"loop", "props", "--param", "a=1e400"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("1e400 is beyond ±1.8e308"), std::string::npos) << r.err;
}

TEST_F(CliHostile, CallParamsWithHostileJsonAreUsageErrors) {
  // Refused before any connection is tried: the socket does not exist.
  const Outcome r = run({"call", "--socket", file("none.sock").string(), "status.get", "[1e400]"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("number overflow at byte 1"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace spmscan::testing_cli
