// loop_params.cpp: fuzz target of the loop-parameter validator — JSON text → loop_spec_from_json
// (plain, composite and family forms) → the curve made and evaluated, and the printed object
// parsed back (to_json must round-trip).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <variant>

#include <nlohmann/json.hpp>

#include "family/family.hpp"
#include "harness.hpp"
#include "model/composite.hpp"
#include "model/loop.hpp"
#include "schema/json_guard.hpp"
#include "schema/loop_json.hpp"

namespace {

using spmscan::fuzz::harness_failure;

// A few points of the curve and its branch starts: must not crash (NaN is the curve's business).
void evaluate(const spmscan::Curve& c) {
  volatile double sink = 0.0;
  for (const double alpha : {0.0, 0.5, 1.5707963267948966, 3.141592653589793, -2.0}) {
    const auto p = c.at(alpha);
    sink = sink + p.x + p.y;
  }
  sink = sink + c.branch_start(spmscan::Branch::kAscending) +
         c.branch_start(spmscan::Branch::kDescending) + c.y_scale();
}

void make_and_evaluate(const spmscan::LoopSpec& spec) {
  using namespace spmscan;
  if (const auto* p = std::get_if<LoopParams>(&spec)) {
    auto loop = Loop::make(*p);
    if (loop) evaluate(loop.value());
  } else if (const auto* terms = std::get_if<std::vector<CompositeTerm>>(&spec)) {
    auto loop = CompositeLoop::make(*terms);
    if (loop) evaluate(loop.value());
  } else {
    auto curve = make_family(std::get<FamilySpec>(spec));
    if (!curve)
      harness_failure("a validated family refused by make_family: " + curve.error().message());
    evaluate(*curve.value());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace spmscan;
  // The one parse every reader of loop objects uses (the CLI's --params, the daemon's lines):
  // a refused text is an answer.
  auto parsed = schema::parse_json(std::string_view(reinterpret_cast<const char*>(data), size));
  if (!parsed) return 0;
  const nlohmann::json& j = parsed.value();
  (void)loop_params_from_json(j, "/params/x");  // the daemon's plain-loop form
  auto spec = loop_spec_from_json(j);
  if (!spec) return 0;
  make_and_evaluate(spec.value());
  const nlohmann::json printed = to_json(spec.value());
  auto again = loop_spec_from_json(printed);
  if (!again) {
    harness_failure("to_json does not round-trip: " + printed.dump() + " → " +
                    again.error().message());
  }
  return 0;
}
