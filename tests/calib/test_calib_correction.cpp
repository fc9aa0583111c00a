// test_calib_correction.cpp: correction.error_per_open_span identified from nested minor loops.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "calib/calib_correction.hpp"
#include "fit/minor_sequence.hpp"
#include "hce/axis.hpp"
#include "hce/correction.hpp"
#include "hce/forward.hpp"

namespace spmscan {
namespace {

const LoopParams kLoop{.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1};

// The displacement a scanner whose minor loops follow `truth` gives the drive x (from −sat).
std::vector<double> respond(const HceOptions& truth, const std::vector<double>& x) {
  HceForward f = HceForward::make(Loop::make(kLoop).value(), truth).value();
  f.reset(-1.0);
  std::vector<double> y(x.size());
  f.run(x, y);
  return y;
}

OpenSpanFit fitted(const HceOptions& truth, const HceOptions& model) {
  const std::vector<double> x = minor_law_drive(-300.0, 300.0, 1500.0);
  const std::vector<double> y = respond(truth, x);
  const MinorRecord rec[1] = {{x, y, -1.0}};
  auto r = fit_error_per_open_span(kLoop, model, rec);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message());
  return r.ok() ? r.value() : OpenSpanFit{};
}

// A model that is the scanner leaves no error, whatever is open.
TEST(CalibCorrection, ExactModelLeavesNoErrorPerSpan) {
  const HceOptions law{.minor_split_exponent = 1.8};
  const OpenSpanFit f = fitted(law, law);
  EXPECT_GT(f.samples, 1000u);
  EXPECT_LT(f.error_per_open_span, 1e-6);
  EXPECT_LT(f.mean_error_nm, 1e-3);
}

// The wrong minor-loop law leaves an error that grows with the open span: a positive slope, the
// larger the further the law is from the scanner's.
TEST(CalibCorrection, WrongLawLeavesErrorGrowingWithOpenSpan) {
  const HceOptions truth{.minor_split_exponent = 1.0};
  const OpenSpanFit near = fitted(truth, {.minor_split_exponent = 1.5});
  const OpenSpanFit far = fitted(truth, {.minor_split_exponent = 2.5});
  EXPECT_GT(near.error_per_open_span, 1e-4);
  EXPECT_GT(far.error_per_open_span, near.error_per_open_span);
  EXPECT_LE(far.error_per_open_span, CorrectionParams::kMaxErrorPerOpenSpan);
  std::printf("error per open span: p 1.5 %.5f, p 2.5 %.5f\n", near.error_per_open_span,
              far.error_per_open_span);
}

// The coefficient fitted on the nested loops predicts, through correction_error_estimate, the
// worst error an HCE of the wrong law makes on a record it was not fitted to — a first-order
// reversal curve −sat → 0 V → −sat, on its way back — to within a factor of two (the estimate
// grows with the open span, the error bulges mid-branch: it is judged at its largest).
TEST(CalibCorrection, EstimateBoundsTheErrorOfAReversalCurve) {
  const HceOptions truth{.minor_split_exponent = 1.0}, model{.minor_split_exponent = 2.5};
  const OpenSpanFit f = fitted(truth, model);
  std::vector<double> x;
  for (int i = 0; i <= 1000; ++i)
    x.push_back(-300.0 + 300.0 * i / 1000.0);
  for (int i = 1; i <= 1000; ++i)
    x.push_back(-300.0 * i / 1000.0);
  const std::vector<double> y = respond(truth, x);
  HceForward m = HceForward::make(Loop::make(kLoop).value(), model).value();
  m.reset(-1.0);
  HceAxis axis = HceAxis::make(Loop::make(kLoop).value(), model).value();
  axis.reset(-1.0);
  const CorrectionParams cp{.error_per_open_span = f.error_per_open_span};
  double worst = 0.0, top = 0.0;
  int bounded = 0, judged = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double yhat = m.step(x[i]);
    axis.drive(yhat);
    if (i > 1100 && i < 1900) {  // the way back, before the loop closes at saturation
      const double e = std::abs(yhat - y[i]), est = correction_error_estimate(axis, cp);
      bounded += est >= e;
      ++judged;
      worst = std::max(worst, e);
      top = std::max(top, est);
    }
  }
  std::printf(
      "reversal curve: k %.4f, bounded on %d of %d samples, worst error %.2f nm, "
      "largest estimate %.2f nm\n",
      f.error_per_open_span, bounded, judged, worst, top);
  EXPECT_GT(top, 0.5 * worst);
  EXPECT_LT(top, 2.0 * worst);
}

TEST(CalibCorrection, RejectsBadRecords) {
  std::vector<double> x(100, 0.0), y(99, 0.0);
  const MinorRecord rec[1] = {{x, y, -1.0}};
  EXPECT_EQ(fit_error_per_open_span(kLoop, {}, rec).error().field, "records[0].y");
  EXPECT_EQ(fit_error_per_open_span(kLoop, {}, {}).error().field, "records");
}

}  // namespace
}  // namespace spmscan
