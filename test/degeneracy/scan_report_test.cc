#include "degeneracy/scan_report.h"

#include <clocale>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace ealio::degeneracy {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

DegeneracyAssessment Sample() {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  H.diagonal() << 1.0, 4.0, 2.0, 10.0, 10.0, 0.0;  // t: kappa 4 along x; r: singular along z
  return AssessDegeneracy(H, 0.25);
}

TEST(ScanReport, HeaderHasTheDocumentedColumns) {
  EXPECT_EQ(ScanReportCsvHeader(),
            "kappa_r,kappa_t,s_r,s_t,s_struct,s_angle,s_deg,weak_rot_x,weak_rot_y,weak_rot_z,"
            "weak_pos_x,weak_pos_y,weak_pos_z,gated,voxels_created,voxels_updated,"
            "voxels_replaced,voxels_refused,sigma_t_m,sigma_r_deg,points_withheld");
}

TEST(ScanReport, RowCarriesTheAssessmentAndCounts) {
  ScanDegeneracyReport report = MakeScanReport(Sample(), true);
  report.voxels_created = 12;
  report.voxels_updated = 30;
  report.voxels_replaced = 2;
  report.voxels_refused = 5;
  const std::vector<std::string> f = Split(ScanReportCsvRow(report));
  ASSERT_EQ(f.size(), Split(ScanReportCsvHeader()).size());
  EXPECT_EQ(f[0], "10000000");  // 10 / epsilon (1e-6)
  EXPECT_EQ(f[1], "4");
  EXPECT_NEAR(std::stod(f[5]), std::exp(-0.25), 1e-9);  // 9 significant digits
  EXPECT_NEAR(std::stod(f[6]), report.assessment.s_deg, 1e-9);
  EXPECT_EQ(f[9], "1");   // weakest rotation: z
  EXPECT_EQ(f[10], "1");  // weakest translation: x
  EXPECT_EQ(f[13], "1");
  EXPECT_EQ(f[14], "12");
  EXPECT_EQ(f[17], "5");
  // H has no rotation information about z: the pose's expected error is unbounded.
  EXPECT_EQ(f[18], "inf");
  EXPECT_EQ(f[19], "inf");
  EXPECT_EQ(f[20], "0");
}

TEST(ScanReport, RowCarriesThePoseUncertaintyAndWithheldPoints) {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  H.diagonal() << 400.0, 1e4, 1e4, 1e6, 1e6, 1e6;  // 5 cm along x, 1 mrad about every axis
  ScanDegeneracyReport report = MakeScanReport(AssessDegeneracy(H, std::nullopt), false);
  report.points_withheld = 7;
  const std::vector<std::string> f = Split(ScanReportCsvRow(report));
  EXPECT_NEAR(std::stod(f[18]), 0.05, 1e-9);
  EXPECT_NEAR(std::stod(f[19]), 1e-3 * 180.0 / M_PI, 1e-9);
  EXPECT_EQ(f[20], "7");
}

TEST(ScanReport, EmptyAngleScoreAndInfiniteKappa) {
  const ScanDegeneracyReport report =
      MakeScanReport(AssessDegeneracy(Eigen::Matrix<double, 6, 6>::Zero(), std::nullopt), false);
  const std::vector<std::string> f = Split(ScanReportCsvRow(report));
  ASSERT_EQ(f.size(), 21u);
  EXPECT_EQ(f[0], "inf");
  EXPECT_EQ(f[5], "");
  EXPECT_EQ(f[13], "0");
}

TEST(ScanReport, DecimalPointSurvivesACommaLocale) {
  const std::string before = ScanReportCsvRow(MakeScanReport(Sample(), false));
  if (std::setlocale(LC_NUMERIC, "de_DE.UTF-8") == nullptr) {
    GTEST_SKIP() << "no de_DE locale installed";
  }
  const std::string after = ScanReportCsvRow(MakeScanReport(Sample(), false));
  std::setlocale(LC_NUMERIC, "C");
  EXPECT_EQ(after, before);
}

}  // namespace
}  // namespace ealio::degeneracy
