#include "io/ply.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/io_error.h"

namespace ealio::io {
namespace {

struct PlyProperty {
  std::string name;
  int bytes = 0;    // of its type
  char kind = 'f';  // 'f' floating, 'i' signed, 'u' unsigned
};

struct PlyHeader {
  bool binary = false;
  std::size_t vertices = 0;
  std::vector<PlyProperty> properties;  // of the vertex element, in order
  std::size_t stride = 0;               // bytes of one binary vertex
};

[[noreturn]] void Bad(const std::string& path, const std::string& why) {
  throw IoError(IoErrorCode::kBadFormat, "PLY '" + path + "': " + why);
}

PlyProperty PropertyOfType(const std::string& type, const std::string& name,
                           const std::string& path) {
  static const struct {
    const char* names[2];
    int bytes;
    char kind;
  } kTypes[] = {{{"char", "int8"}, 1, 'i'},     {{"uchar", "uint8"}, 1, 'u'},
                {{"short", "int16"}, 2, 'i'},   {{"ushort", "uint16"}, 2, 'u'},
                {{"int", "int32"}, 4, 'i'},     {{"uint", "uint32"}, 4, 'u'},
                {{"float", "float32"}, 4, 'f'}, {{"double", "float64"}, 8, 'f'}};
  for (const auto& t : kTypes) {
    if (type == t.names[0] || type == t.names[1]) return {name, t.bytes, t.kind};
  }
  Bad(path, "unknown property type '" + type + "'");
}

PlyHeader ReadHeader(std::istream& in, const std::string& path) {
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) Bad(path, "no 'ply' magic line");
  PlyHeader h;
  bool in_vertex = false, seen_vertex = false, format = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ss(line);
    std::string key;
    ss >> key;
    if (key == "end_header") {
      if (!format) Bad(path, "no format line");
      if (!seen_vertex) Bad(path, "no vertex element");
      return h;
    }
    if (key == "format") {
      std::string f;
      ss >> f;
      if (f != "ascii" && f != "binary_little_endian") Bad(path, "format '" + f + "' not read");
      h.binary = f == "binary_little_endian";
      format = true;
    } else if (key == "element") {
      std::string name;
      ss >> name;
      in_vertex = name == "vertex";
      if (in_vertex) {
        if (!(ss >> h.vertices)) Bad(path, "vertex element without a count");
        seen_vertex = true;
      } else if (!seen_vertex) {
        Bad(path, "an element '" + name + "' before the vertices is not read");
      }
    } else if (key == "property" && in_vertex) {
      std::string type, name;
      ss >> type >> name;
      if (type == "list") Bad(path, "a list property in the vertex element");
      h.properties.push_back(PropertyOfType(type, name, path));
      h.stride += h.properties.back().bytes;
    }
  }
  Bad(path, "no end_header line");
}

double Decode(const char* at, const PlyProperty& p) {
  const auto as = [at](auto v) {
    std::memcpy(&v, at, sizeof(v));
    return static_cast<double>(v);
  };
  switch (p.kind) {
    case 'f':
      return p.bytes == 4 ? as(float{}) : as(double{});
    case 'i':
      return p.bytes == 1   ? as(std::int8_t{})
             : p.bytes == 2 ? as(std::int16_t{})
                            : as(std::int32_t{});
    default:
      return p.bytes == 1   ? as(std::uint8_t{})
             : p.bytes == 2 ? as(std::uint16_t{})
                            : as(std::uint32_t{});
  }
}

// Where each field sits among the properties (-1: absent).
struct FieldIndex {
  int x = -1, y = -1, z = -1, intensity = -1, time = -1;
};

FieldIndex IndexFields(const PlyHeader& h, const std::string& path) {
  FieldIndex f;
  for (int i = 0; i < static_cast<int>(h.properties.size()); ++i) {
    const std::string& n = h.properties[i].name;
    if (n == "x") f.x = i;
    if (n == "y") f.y = i;
    if (n == "z") f.z = i;
    if (n == "intensity" || (n == "scalar_intensity" && f.intensity < 0)) f.intensity = i;
    if (n == "time") f.time = i;
  }
  if (f.x < 0 || f.y < 0 || f.z < 0) Bad(path, "the vertices have no x y z");
  return f;
}

PcdPoint PointOf(const std::vector<double>& values, const FieldIndex& f) {
  PcdPoint q;
  q.p = Eigen::Vector3f(static_cast<float>(values[f.x]), static_cast<float>(values[f.y]),
                        static_cast<float>(values[f.z]));
  if (f.intensity >= 0) q.intensity = static_cast<float>(values[f.intensity]);
  if (f.time >= 0) q.time = values[f.time];
  return q;
}

[[noreturn]] void Truncated(const std::string& path, std::size_t read, std::size_t expected) {
  throw IoError(IoErrorCode::kTruncated, "PLY '" + path + "': the body ends after " +
                                             std::to_string(read) + " of " +
                                             std::to_string(expected) + " vertices");
}

}  // namespace

std::vector<PcdPoint> ReadPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(IoErrorCode::kFileMissing, "cannot open PLY '" + path + "'");
  const PlyHeader h = ReadHeader(in, path);
  const FieldIndex fields = IndexFields(h, path);
  // The header's count is checked against the file before anything is allocated for it: a
  // corrupt count must not ask for gigabytes.
  in.clear();  // a header that ends the file leaves eofbit set
  const std::streamoff body_start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  const std::size_t body_bytes =
      body_start >= 0 && end >= body_start ? static_cast<std::size_t>(end - body_start) : 0;
  in.seekg(body_start >= 0 ? body_start : 0);
  if (h.binary && h.vertices > body_bytes / h.stride) {
    Truncated(path, body_bytes / h.stride, h.vertices);
  }
  std::vector<PcdPoint> out;
  // An ASCII vertex takes two bytes a property at least ("0 ").
  out.reserve(std::min(h.vertices, body_bytes / (2 * h.properties.size())));
  std::vector<double> values(h.properties.size());
  std::vector<char> record(h.stride);
  for (std::size_t v = 0; v < h.vertices; ++v) {
    if (h.binary) {
      if (!in.read(record.data(), static_cast<std::streamsize>(record.size()))) {
        Truncated(path, v, h.vertices);
      }
      std::size_t offset = 0;
      for (std::size_t k = 0; k < h.properties.size(); ++k) {
        values[k] = Decode(record.data() + offset, h.properties[k]);
        offset += h.properties[k].bytes;
      }
    } else {
      for (double& value : values) {
        if (!(in >> value)) Truncated(path, v, h.vertices);
      }
    }
    out.push_back(PointOf(values, fields));
  }
  return out;
}

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool IsCloudFile(const std::string& path) {
  const std::string ext = LowerExtension(path);
  return ext == ".pcd" || ext == ".ply";
}

std::vector<PcdPoint> ReadCloudFile(const std::string& path) {
  const std::string ext = LowerExtension(path);
  if (ext == ".pcd") return ReadPcd(path);
  if (ext == ".ply") return ReadPly(path);
  throw IoError(IoErrorCode::kBadFormat,
                "'" + path + "' is no point-cloud file (expected .pcd or .ply)");
}

}  // namespace ealio::io
