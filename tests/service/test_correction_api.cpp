// test_correction_api.cpp: correction.get/set with max_error_nm (the correction between frames,
// issue 12 §5), validated by path, persisted, and in the status.
#include "service_rig.hpp"

namespace spmscan::service_test {
namespace {

using nlohmann::json;

TEST(CorrectionApi, SetGetPersistAndStatus) {
  Rig rig;
  json g = rig.call("correction.get");
  EXPECT_EQ(g["correction"]["max_error_nm"], 0.0) << g.dump();
  EXPECT_EQ(g["feedback_hold"], false);
  EXPECT_EQ(g["between_frames"], 0);
  const json r = rig.call("correction.set", {{"max_error_nm", 5.0}});
  EXPECT_EQ(r["correction"]["max_error_nm"], 5.0) << r.dump();
  EXPECT_EQ(r["correction"]["settle_s"], rig.engine->settings().correction.settle_s);
  EXPECT_EQ(rig.engine->settings().correction_max_error_nm, 5.0);
  api::Persistence again(rig.cfg.state_dir);
  std::vector<std::string> warnings;
  const engine::Settings s = api::initial_settings(rig.cfg, again, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(s.correction_max_error_nm, 5.0);
  const json st = rig.call("status.get");
  EXPECT_EQ(st["correction"]["between_frames"], 0) << st.dump();
  EXPECT_TRUE(st["hce"]["creep_nm"].contains("x")) << st.dump();
}

TEST(CorrectionApi, BadValuesAreRefusedByPathAndChangeNothing) {
  Rig rig;
  for (const auto& [key, v] : {std::pair<const char*, json>{"max_error_nm", -1.0},
                               {"max_error_nm", 2e6},
                               {"max_error_nm", "5"},
                               {"settle_s", 61.0}}) {
    const json e = rig.error("correction.set", {{key, v}});
    EXPECT_EQ(e["data"]["field"], std::string("/") + key) << e.dump();
    EXPECT_EQ(rig.engine->settings().correction_max_error_nm, 0.0);
  }
  const json e = rig.error("correction.set", {{"max_error", 1.0}});
  EXPECT_EQ(e["data"]["field"], "/max_error") << e.dump();
}

}  // namespace
}  // namespace spmscan::service_test
