#include "degeneracy/scan_report.h"

#include <cmath>
#include <cstdio>

namespace ealio::degeneracy {
namespace {

// printf follows LC_NUMERIC, which a host program may have set to a decimal-comma locale, so the
// decimal point is restored by hand; infinities are spelled the same everywhere.
std::string Real(double v) {
  if (std::isinf(v)) return v > 0.0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  std::string s(buf);
  for (char& c : s) {
    if (c == ',') c = '.';
  }
  return s;
}

}  // namespace

ScanDegeneracyReport MakeScanReport(const DegeneracyAssessment& assessment, bool gated) {
  ScanDegeneracyReport report;
  report.assessment = assessment;
  report.gated = gated;
  return report;
}

std::string ScanReportCsvHeader() {
  return "kappa_r,kappa_t,s_r,s_t,s_struct,s_angle,s_deg,weak_rot_x,weak_rot_y,weak_rot_z,"
         "weak_pos_x,weak_pos_y,weak_pos_z,gated,voxels_created,voxels_updated,"
         "voxels_replaced,voxels_refused,sigma_t_m,sigma_r_deg,points_withheld";
}

std::string ScanReportCsvRow(const ScanDegeneracyReport& report) {
  const DegeneracyAssessment& a = report.assessment;
  std::string row = Real(a.rotation.kappa) + "," + Real(a.translation.kappa) + "," + Real(a.s_r) +
                    "," + Real(a.s_t) + "," + Real(a.s_struct) + "," +
                    (a.s_angle ? Real(*a.s_angle) : std::string()) + "," + Real(a.s_deg);
  for (const Eigen::Vector3d* v :
       {&a.rotation.weakest_direction, &a.translation.weakest_direction}) {
    for (int i = 0; i < 3; ++i) row += "," + Real((*v)(i));
  }
  row += report.gated ? ",1" : ",0";
  for (int n : {report.voxels_created, report.voxels_updated, report.voxels_replaced,
                report.voxels_refused}) {
    row += "," + std::to_string(n);
  }
  row += "," + Real(a.sigma_translation) + "," + Real(a.sigma_rotation * 180.0 / M_PI) + "," +
         std::to_string(report.points_withheld);
  return row;
}

}  // namespace ealio::degeneracy
