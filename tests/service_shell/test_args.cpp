// test_args.cpp: spmscand's command line — every flag, both value spellings, and the refusals.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "service/args.hpp"

namespace spmscan::service {
namespace {

TEST(Args, TakesEveryFlagInBothSpellings) {
  const Args a = parse_args({"--config", "/etc/x.json", "--log-level=debug", "--check-config"});
  EXPECT_EQ(a.error, "");
  EXPECT_EQ(a.config_path, "/etc/x.json");
  EXPECT_EQ(a.log_level, "debug");
  EXPECT_TRUE(a.check_config);
  EXPECT_FALSE(a.help);
  EXPECT_FALSE(a.version);
  const Args b = parse_args({"--config=/a b.json", "--log-level", "warn"});
  EXPECT_EQ(b.error, "");
  EXPECT_EQ(b.config_path, "/a b.json");
  EXPECT_EQ(b.log_level, "warn");
  EXPECT_FALSE(b.check_config);
}

TEST(Args, NoneIsTheEmbeddedDefault) {
  const Args a = parse_args({});
  EXPECT_EQ(a.error, "");
  EXPECT_EQ(a.config_path, "");
  EXPECT_EQ(a.log_level, "");
  EXPECT_FALSE(a.check_config);
}

TEST(Args, HelpAndVersion) {
  EXPECT_TRUE(parse_args({"--help"}).help);
  EXPECT_TRUE(parse_args({"-h"}).help);
  EXPECT_TRUE(parse_args({"--version"}).version);
  const std::string text = usage();
  for (const char* flag :
       {"--config", "--log-level", "--check-config", "--help", "--version", "Exit status"}) {
    EXPECT_NE(text.find(flag), std::string::npos) << flag << " missing from:\n" << text;
  }
}

TEST(Args, RefusesUnknownAndIncompleteArguments) {
  const Args unknown = parse_args({"--bogus"});
  EXPECT_NE(unknown.error.find("--bogus"), std::string::npos) << unknown.error;
  EXPECT_NE(parse_args({"--config"}).error, "");
  EXPECT_NE(parse_args({"stray"}).error, "");
}

}  // namespace
}  // namespace spmscan::service
