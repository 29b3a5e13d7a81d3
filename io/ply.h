// PLY point clouds (Stanford Triangle Format), as CloudCompare and Open3D write scans: the
// vertex element's x y z and, where present, an intensity (`intensity` or
// `scalar_intensity`) and a per-point `time`. ASCII and binary little-endian bodies; any
// numeric property type; faces and other elements after the vertices are ignored.
#pragma once

#include <string>
#include <vector>

#include "io/pcd.h"

namespace ealio::io {

// Throws IoError naming the file: kFileMissing, kBadFormat (no "ply" magic, a big-endian or
// unknown format, no vertex element, no x y z, a list property in the vertices) or kTruncated
// (the body ends before the header's vertex count).
std::vector<PcdPoint> ReadPly(const std::string& path);

// The file name's extension in lower case, with its dot (".pcd"; "" without one).
std::string LowerExtension(const std::string& path);

// Whether `path` names a point-cloud file these readers take: .pcd or .ply (any case).
bool IsCloudFile(const std::string& path);

// ReadPcd or ReadPly by the file's extension; IoError(kBadFormat) for another extension.
std::vector<PcdPoint> ReadCloudFile(const std::string& path);

}  // namespace ealio::io
