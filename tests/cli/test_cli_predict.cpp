// test_cli_predict.cpp: `spmscan loop predict` — the forward model on a drive, as a user runs it.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "cli_fixture.hpp"
#include "schema/loop_json.hpp"

namespace spmscan {
namespace {

using testing_cli::Outcome;

class CliPredict : public testing_cli::CliFixture {};

// The numbers of each CSV row after the header, split at commas (text columns skipped).
std::vector<std::vector<double>> csv_rows(const std::string& text, std::string* header) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string c;
    while (std::getline(cells, c, ','))
      if (!c.empty() && (std::isdigit(c[0]) || c[0] == '-')) row.push_back(std::stod(c));
    rows.push_back(row);
  }
  return rows;
}

// compensate's drives, predicted, give the targets back (nested minor loops on the way); a
// table law predicts a different displacement from the same drives.
TEST_F(CliPredict, PredictionOfTheCompensatedDriveIsTheTarget) {
  const LoopParams leaf{.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1};
  const auto pf = write("p.json", to_json(leaf).dump());
  std::string traj;
  std::vector<double> y;
  double at = -955.0;
  for (double to : {600.0, -300.0, 400.0, 0.0, 900.0, -900.0}) {
    for (int i = 1; i <= 100; ++i) {
      y.push_back(at + (to - at) * i / 100);
      traj += std::to_string(y.back()) + "\n";
    }
    at = to;
  }
  const Outcome c =
      run({"loop", "compensate", "--params", pf.string(), write("t.txt", traj).string()});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  std::string header, x_text = "x\n";
  for (const auto& row : csv_rows(c.out, &header))  // y_target,x_drive,status → x
    x_text += std::to_string(row.at(1)) + "\n";
  const auto drives = write("drive.csv", x_text);
  const Outcome p = run({"loop", "predict", "--params", pf.string(), drives.string()});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const auto rows = csv_rows(p.out, &header);
  EXPECT_EQ(header, "x_drive,y_predicted");
  ASSERT_EQ(rows.size(), y.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i)
    worst = std::max(worst, std::abs(rows[i].at(1) - y[i]));
  EXPECT_LT(worst, 1e-3);  // nm (std::to_string keeps 6 decimals of the drive)

  const Outcome t =
      run({"loop", "predict", "--params", pf.string(), "--minor-law", "table", "--p", "1.5",
           "--table-amplitude", "0.1,0.3,0.8", "--table-ratio", "0.05,0.2,0.8", drives});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto trows = csv_rows(t.out, &header);
  ASSERT_EQ(trows.size(), y.size());
  double differ = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i)
    differ = std::max(differ, std::abs(trows[i].at(1) - y[i]));
  EXPECT_GT(differ, 1.0);  // nm: the law matters on the minor loops
}

TEST_F(CliPredict, BadLawsAreRefusedNamingTheFlag) {
  const LoopParams leaf{.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1};
  const auto pf = write("p.json", to_json(leaf).dump());
  const auto d = write("d.txt", "0\n100\n-100\n");
  Outcome r = run({"loop", "predict", "--params", pf.string(), "--minor-law", "table", d.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--table-amplitude"), std::string::npos) << r.err;
  r = run({"loop", "predict", "--params", pf.string(), "--p", "9", d.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--p = 9"), std::string::npos) << r.err;
  r = run({"loop", "predict", "--params", pf.string(), "--minor-law", "table", "--table-amplitude",
           "0.3,0.1", "--table-ratio", "0.1,0.2", d.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("amplitude[1]"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace spmscan
