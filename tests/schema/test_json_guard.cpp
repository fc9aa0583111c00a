// test_json_guard.cpp: parse_json refuses every hostile text with a typed kind and its offset,
// and keeps good texts (and exact integers) intact.
#include <gtest/gtest.h>

#include <string>

#include "schema/json_guard.hpp"

namespace spmscan::schema {
namespace {

using nlohmann::json;

JsonError error_of(std::string_view text, const JsonLimits& limits = {}) {
  const JsonResult r = parse_json(text, limits);
  EXPECT_FALSE(r.ok()) << "accepted: " << text.substr(0, 80);
  return r.ok() ? JsonError{} : r.error();
}

std::string nested(std::size_t depth, const std::string& inner = "1") {
  return std::string(depth, '[') + inner + std::string(depth, ']');
}

TEST(JsonGuard, ParsesGoodTexts) {
  const JsonResult r = parse_json(R"( {"a": [1, -2, 3.5, true, null, "é\u00e9"], "b": {}} )");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value(), json::parse(R"({"a": [1, -2, 3.5, true, null, "éé"], "b": {}})"));
  EXPECT_EQ(parse_json("[]").value(), json::array());
  EXPECT_EQ(parse_json("\"x\"").value(), "x");
}

TEST(JsonGuard, IntegersAreExactAcrossInt64AndUint64) {
  const JsonResult r = parse_json("[-9223372036854775808, 18446744073709551615, 1E2]");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r.value()[0].is_number_integer());
  EXPECT_EQ(r.value()[0].get<std::int64_t>(), INT64_MIN);
  EXPECT_TRUE(r.value()[1].is_number_unsigned());
  EXPECT_EQ(r.value()[1].get<std::uint64_t>(), UINT64_MAX);
  EXPECT_EQ(r.value()[2].get<double>(), 100.0);
  EXPECT_EQ(r.value().dump(), "[-9223372036854775808,18446744073709551615,100.0]");
}

TEST(JsonGuard, NumberOverflowIsTypedWithItsOffset) {
  for (const std::string n : {"1e400", "-1e400", "2e308"}) {
    const JsonError e = error_of("{\"id\": " + n + "}");
    EXPECT_EQ(e.kind, JsonErrorKind::kNumberOverflow) << n << ": " << e.message;
    EXPECT_EQ(e.offset, 7u) << n;
    EXPECT_EQ(e.message, "number overflow at byte 7: " + n + " is beyond ±1.8e308");
  }
  const JsonError big = error_of("[0, " + std::string(309, '9') + "]");
  EXPECT_EQ(big.kind, JsonErrorKind::kNumberOverflow) << big.message;
  EXPECT_EQ(big.offset, 4u);
  EXPECT_NE(big.message.find("(309 characters)"), std::string::npos) << big.message;
  // 308 digits still fit a double.
  EXPECT_TRUE(parse_json(std::string(308, '9')).ok());
}

TEST(JsonGuard, DeepNestingIsRefusedBeforeTheDomIsBuilt) {
  EXPECT_TRUE(parse_json(nested(kMaxJsonDepth)).ok());
  const JsonError e = error_of(nested(kMaxJsonDepth + 1));
  EXPECT_EQ(e.kind, JsonErrorKind::kTooDeep);
  EXPECT_EQ(e.offset, kMaxJsonDepth);
  EXPECT_EQ(e.message, "nesting deeper than 64 levels at byte 64");
  for (const std::size_t depth : {58000u, 1000000u}) {  // the stack would overflow on these
    EXPECT_EQ(error_of(nested(depth)).kind, JsonErrorKind::kTooDeep);
    EXPECT_EQ(error_of(std::string(depth, '[')).kind, JsonErrorKind::kTooDeep);  // unclosed
  }
  std::string objects;
  for (int i = 0; i < 100000; ++i)
    objects += "{\"a\":";
  EXPECT_EQ(error_of(objects).kind, JsonErrorKind::kTooDeep);
  EXPECT_EQ(error_of(nested(3), JsonLimits{.max_depth = 2}).kind, JsonErrorKind::kTooDeep);
}

TEST(JsonGuard, BracketsInStringsDoNotCount) {
  EXPECT_TRUE(parse_json("[\"" + std::string(1000, '[') + "\\\"[\"]").ok());
}

TEST(JsonGuard, NulByteAnywhereIsRefused) {
  const std::string two = std::string("{\"a\":1}") + '\0' + "{\"b\":2}";
  const JsonError e = error_of(two);
  EXPECT_EQ(e.kind, JsonErrorKind::kNulByte);
  EXPECT_EQ(e.offset, 7u);
  EXPECT_EQ(e.message, "NUL byte at byte 7");
  EXPECT_EQ(error_of(std::string("[\"a") + '\0' + "\"]").kind, JsonErrorKind::kNulByte);
}

TEST(JsonGuard, InvalidUtf8IsRefusedWithTheOffset) {
  for (const std::string bad :
       {"\xff", "\xc3\x28", "\xe0\x80\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xc3"}) {
    const JsonError e = error_of("[\"ab" + bad + "\"]");
    EXPECT_EQ(e.kind, JsonErrorKind::kInvalidUtf8) << e.message;
    EXPECT_EQ(e.offset, 4u) << e.message;
  }
  EXPECT_TRUE(parse_json("[\"\xf0\x9f\x94\xac \xe2\x82\xac \xc3\xa9\"]").ok());  // 🔬 € é
}

TEST(JsonGuard, DuplicateKeysAreRefusedUnlessAllowed) {
  const JsonError e = error_of(R"({"a": 1, "b": {"c": 2, "c": 3}})");
  EXPECT_EQ(e.kind, JsonErrorKind::kDuplicateKey);
  EXPECT_EQ(e.offset, 23u);
  EXPECT_EQ(e.message, "duplicate key at byte 23: \"c\" appears twice in one object");
  // An escaped spelling of the same key is the same key, and the offset is its opening quote.
  EXPECT_EQ(error_of(R"({"ab": 1, "a\u0062": 2})").offset, 10u);
  EXPECT_EQ(error_of(R"({"a\"": 1, "a\"": 2})").offset, 11u);
  const JsonResult last =
      parse_json(R"({"a": 1, "a": 2})", JsonLimits{.reject_duplicate_keys = false});
  ASSERT_TRUE(last.ok());
  EXPECT_EQ(last.value(), json({{"a", 2}}));
  EXPECT_TRUE(parse_json(R"([{"a": 1}, {"a": 2}])").ok());  // equal keys in two objects
}

TEST(JsonGuard, SyntaxErrorsNameTheByte) {
  JsonError e = error_of("not json");
  EXPECT_EQ(e.kind, JsonErrorKind::kSyntax);
  EXPECT_EQ(e.offset, 1u);
  EXPECT_EQ(e.message.rfind("syntax error at byte 1: ", 0), 0u) << e.message;
  EXPECT_EQ(error_of(R"({"a": )").kind, JsonErrorKind::kSyntax);
  EXPECT_EQ(error_of("").kind, JsonErrorKind::kSyntax);
  EXPECT_EQ(error_of("{} {}").kind, JsonErrorKind::kSyntax);
  EXPECT_EQ(error_of("[NaN]").kind, JsonErrorKind::kSyntax);
  EXPECT_EQ(error_of("[Infinity]").kind, JsonErrorKind::kSyntax);
  e = error_of("{\n  \"a\": 1,\n  \"b\": ]\n}");
  EXPECT_EQ(e.offset, 19u);
  EXPECT_NE(e.message.find("at byte 19 (line 3, column 8)"), std::string::npos) << e.message;
}

TEST(JsonGuard, TooLargeIsRefusedBeforeParsing) {
  const JsonError e = error_of("[1, 2, 3]", JsonLimits{.max_bytes = 4});
  EXPECT_EQ(e.kind, JsonErrorKind::kTooLarge);
  EXPECT_EQ(e.offset, 4u);
}

TEST(JsonGuard, KindNamesAreTokens) {
  EXPECT_STREQ(json_error_kind_name(JsonErrorKind::kNumberOverflow), "number_overflow");
  EXPECT_STREQ(json_error_kind_name(JsonErrorKind::kTooDeep), "too_deep");
  EXPECT_STREQ(json_error_kind_name(JsonErrorKind::kNulByte), "nul_byte");
  EXPECT_STREQ(json_error_kind_name(JsonErrorKind::kInvalidUtf8), "invalid_utf8");
  EXPECT_STREQ(json_error_kind_name(JsonErrorKind::kDuplicateKey), "duplicate_key");
  EXPECT_STREQ(json_error_kind_name(JsonErrorKind::kTooLarge), "too_large");
  EXPECT_STREQ(json_error_kind_name(JsonErrorKind::kSyntax), "syntax");
}

}  // namespace
}  // namespace spmscan::schema
