// What the degeneracy assessment and the map update did with one scan, for the per-scan
// scans.csv. The pipeline fills the voxel counts while it drives the map.
#pragma once

#include <string>

#include "degeneracy/degeneracy_score.h"

namespace ealio::degeneracy {

struct ScanDegeneracyReport {
  DegeneracyAssessment assessment;  // kappas, singular values, weakest directions, scores
  bool gated = false;               // true when eq. (16) kept the scan out of the map
  int voxels_created = 0;
  int voxels_updated = 0;
  int voxels_replaced = 0;  // hash collisions
  int voxels_refused = 0;   // by the protection rule (a gated scan counts none)
  int points_withheld = 0;  // by direction-aware insertion (MapUpdatePolicy)
};

// The report of one scan: the assessment and the frame gate; voxel counts left at zero.
ScanDegeneracyReport MakeScanReport(const DegeneracyAssessment& assessment, bool gated);

// "kappa_r,kappa_t,s_r,s_t,s_struct,s_angle,s_deg,weak_rot_x,weak_rot_y,weak_rot_z,
//  weak_pos_x,weak_pos_y,weak_pos_z,gated,voxels_created,voxels_updated,voxels_replaced,
//  voxels_refused,sigma_t_m,sigma_r_deg,points_withheld" (no newline). The pipeline prepends its
//  own columns (time, ...).
std::string ScanReportCsvHeader();

// One row in the header's order (no newline): reals with 9 significant digits, "inf" for an
// infinite kappa, an empty s_angle field when no angle residual was used, gated as 0/1.
std::string ScanReportCsvRow(const ScanDegeneracyReport& report);

}  // namespace ealio::degeneracy
