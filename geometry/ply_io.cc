// SPDX-License-Identifier: Apache-2.0
#include "geometry/ply_io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "geometry/rig_frames.h"
#include "util/atomic_file.h"
#include "util/check.h"
#include "util/errors.h"

namespace nbv::geometry {
namespace {

enum class Scalar { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };
enum class Format { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct Property {
  std::string name;
  Scalar type = Scalar::kFloat32;
  bool is_list = false;
  Scalar count_type = Scalar::kUInt8;
};

struct Element {
  std::string name;
  int64_t count = 0;
  std::vector<Property> properties;
};

bool ParseScalar(const std::string& name, Scalar* type) {
  static const std::pair<const char*, Scalar> kNames[] = {{"char", Scalar::kInt8},
                                                          {"int8", Scalar::kInt8},
                                                          {"uchar", Scalar::kUInt8},
                                                          {"uint8", Scalar::kUInt8},
                                                          {"short", Scalar::kInt16},
                                                          {"int16", Scalar::kInt16},
                                                          {"ushort", Scalar::kUInt16},
                                                          {"uint16", Scalar::kUInt16},
                                                          {"int", Scalar::kInt32},
                                                          {"int32", Scalar::kInt32},
                                                          {"uint", Scalar::kUInt32},
                                                          {"uint32", Scalar::kUInt32},
                                                          {"float", Scalar::kFloat32},
                                                          {"float32", Scalar::kFloat32},
                                                          {"double", Scalar::kFloat64},
                                                          {"float64", Scalar::kFloat64}};
  for (const auto& [text, value] : kNames) {
    if (name == text) {
      *type = value;
      return true;
    }
  }
  return false;
}

size_t SizeOf(Scalar type) {
  switch (type) {
    case Scalar::kInt8:
    case Scalar::kUInt8:
      return 1;
    case Scalar::kInt16:
    case Scalar::kUInt16:
      return 2;
    case Scalar::kInt32:
    case Scalar::kUInt32:
    case Scalar::kFloat32:
      return 4;
    case Scalar::kFloat64:
      return 8;
  }
  return 0;
}

bool IsInteger(Scalar type) { return type != Scalar::kFloat32 && type != Scalar::kFloat64; }

// Reads scalars from the body of a PLY file in any of the three formats.
class BodyCursor {
 public:
  BodyCursor(const std::string& path, const std::string& data, size_t offset, Format format)
      : path_(path), data_(data), offset_(offset), format_(format) {}

  double Read(Scalar type, const std::string& element) {
    if (format_ == Format::kAscii) return ReadAscii(element);
    const size_t size = SizeOf(type);
    if (offset_ + size > data_.size()) {
      throw ParseError(path_, "unexpected end of data in element '" + element + "'");
    }
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + offset_, size);
    offset_ += size;
    if (format_ == Format::kBinaryBigEndian) {
      for (size_t i = 0; i < size / 2; ++i) std::swap(bytes[i], bytes[size - 1 - i]);
    }
    switch (type) {
      case Scalar::kInt8:
        return static_cast<int8_t>(bytes[0]);
      case Scalar::kUInt8:
        return bytes[0];
      case Scalar::kInt16:
        return Load<int16_t>(bytes);
      case Scalar::kUInt16:
        return Load<uint16_t>(bytes);
      case Scalar::kInt32:
        return Load<int32_t>(bytes);
      case Scalar::kUInt32:
        return Load<uint32_t>(bytes);
      case Scalar::kFloat32:
        return Load<float>(bytes);
      case Scalar::kFloat64:
        return Load<double>(bytes);
    }
    return 0;
  }

  // A list's item count: an integer >= 0 that the rest of the body can hold (every item takes at
  // least a byte), so a corrupt count is an error before it is cast or looped over.
  int64_t ReadCount(Scalar type, const std::string& element) {
    const double count = Read(type, element);
    if (!(count >= 0) || count != std::floor(count) ||
        count > static_cast<double>(data_.size() - std::min(offset_, data_.size()))) {
      throw ParseError(path_,
                       0,
                       element,
                       "list count " + std::to_string(count) +
                           " is not a count of items the rest of the file can hold");
    }
    return static_cast<int64_t>(count);
  }

  // True when only whitespace (ASCII) or nothing (binary) follows what was read.
  bool AtEnd() {
    if (format_ == Format::kAscii) {
      while (offset_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[offset_]))) {
        ++offset_;
      }
    }
    return offset_ >= data_.size();
  }

 private:
  template <typename T>
  static double Load(const unsigned char* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return static_cast<double>(value);
  }

  double ReadAscii(const std::string& element) {
    while (offset_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[offset_]))) {
      ++offset_;
    }
    if (offset_ >= data_.size()) {
      throw ParseError(path_, "unexpected end of data in element '" + element + "'");
    }
    const char* start = data_.c_str() + offset_;
    char* end = nullptr;
    const double value = std::strtod(start, &end);
    if (end == start) {
      throw ParseError(path_,
                       "not a number in element '" + element + "': '" +
                           std::string(start, std::min<size_t>(16, std::strlen(start))) + "'");
    }
    offset_ += static_cast<size_t>(end - start);
    return value;
  }

  const std::string& path_;
  const std::string& data_;
  size_t offset_;
  Format format_;
};

// Parses the header; returns the offset of the body.
size_t ParseHeader(const std::string& path,
                   const std::string& data,
                   Format* format,
                   std::vector<Element>* elements) {
  std::istringstream stream(data);
  std::string line;
  int line_number = 0;
  auto next_line = [&]() {
    if (!std::getline(stream, line)) {
      throw ParseError(path, line_number, "", "header ends without 'end_header'");
    }
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
  };
  next_line();
  if (line != "ply") throw ParseError(path, 1, "", "not a PLY file (first line is not 'ply')");
  bool have_format = false;
  while (true) {
    next_line();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") break;
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      std::string name;
      words >> name;
      if (name == "ascii") {
        *format = Format::kAscii;
      } else if (name == "binary_little_endian") {
        *format = Format::kBinaryLittleEndian;
      } else if (name == "binary_big_endian") {
        *format = Format::kBinaryBigEndian;
      } else {
        throw ParseError(path, line_number, "format", "unknown PLY format '" + name + "'");
      }
      have_format = true;
    } else if (keyword == "element") {
      Element element;
      words >> element.name >> element.count;
      if (!words || element.count < 0) {
        throw ParseError(path, line_number, "element", "malformed element line '" + line + "'");
      }
      elements->push_back(element);
    } else if (keyword == "property") {
      if (elements->empty()) {
        throw ParseError(path, line_number, "property", "property before any element");
      }
      Property property;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> property.name;
        property.is_list = true;
        if (!ParseScalar(count_type, &property.count_type) || !IsInteger(property.count_type) ||
            !ParseScalar(item_type, &property.type)) {
          throw ParseError(path, line_number, "property", "bad list types in '" + line + "'");
        }
      } else {
        words >> property.name;
        if (!ParseScalar(type, &property.type)) {
          throw ParseError(path, line_number, "property", "unknown type '" + type + "'");
        }
      }
      if (property.name.empty()) {
        throw ParseError(path, line_number, "property", "property without a name");
      }
      elements->back().properties.push_back(property);
    } else {
      throw ParseError(path, line_number, "", "unknown header keyword '" + keyword + "'");
    }
  }
  if (!have_format) throw ParseError(path, "header has no 'format' line");
  const std::streamoff offset = stream.tellg();
  return offset < 0 ? data.size() : static_cast<size_t>(offset);
}

}  // namespace

// The fewest bytes one item of `element` takes in the body: the binary sizes of its scalars and
// list counts, or in ASCII one digit and one separator each.
size_t MinItemBytes(const Element& element, Format format) {
  size_t bytes = 0;
  for (const Property& property : element.properties) {
    bytes += format == Format::kAscii
                 ? 2
                 : SizeOf(property.is_list ? property.count_type : property.type);
  }
  return bytes;
}

TriangleMesh ReadPly(const std::string& path, PlyReadSummary* summary, double world_bound_m) {
  const std::string data = ReadFile(path);
  Format format = Format::kAscii;
  std::vector<Element> elements;
  const size_t body = ParseHeader(path, data, &format, &elements);
  // Counts bound what is allocated: a header may not claim more items than the body can hold.
  for (const Element& element : elements) {
    const size_t min_bytes = std::max<size_t>(1, MinItemBytes(element, format));
    const int64_t capacity = static_cast<int64_t>((data.size() - body) / min_bytes);
    if (element.count > capacity) {
      throw ParseError(path,
                       0,
                       "element " + element.name,
                       "the header declares " + std::to_string(element.count) + " items; the " +
                           std::to_string(data.size() - body) + " bytes of data hold at most " +
                           std::to_string(capacity));
    }
  }
  BodyCursor cursor(path, data, body, format);

  TriangleMesh mesh;
  PlyReadSummary local_summary;
  bool have_vertices = false;
  for (const Element& element : elements) {
    if (element.name == "vertex") {
      have_vertices = true;
      int axis_of[3] = {-1, -1, -1};
      for (size_t i = 0; i < element.properties.size(); ++i) {
        const std::string& name = element.properties[i].name;
        if (name.size() == 1 && name[0] >= 'x' && name[0] <= 'z') {
          if (element.properties[i].is_list) {
            throw ParseError(path, "vertex property '" + name + "' must be a scalar");
          }
          axis_of[name[0] - 'x'] = static_cast<int>(i);
        }
      }
      for (int axis = 0; axis < 3; ++axis) {
        if (axis_of[axis] < 0) {
          throw ParseError(
              path, 0, "vertex", std::string("missing property '") + char('x' + axis) + "'");
        }
      }
      mesh.vertices.resize(static_cast<size_t>(element.count));
      for (int64_t v = 0; v < element.count; ++v) {
        for (size_t i = 0; i < element.properties.size(); ++i) {
          const Property& property = element.properties[i];
          if (property.is_list) {
            const int64_t count = cursor.ReadCount(property.count_type, element.name);
            for (int64_t k = 0; k < count; ++k) cursor.Read(property.type, element.name);
            continue;
          }
          const double value = cursor.Read(property.type, element.name);
          for (int axis = 0; axis < 3; ++axis) {
            if (axis_of[axis] == static_cast<int>(i))
              mesh.vertices[v][axis] = static_cast<float>(value);
          }
        }
        if (!mesh.vertices[v].allFinite()) {
          throw ParseError(path, 0, "vertex " + std::to_string(v), "non-finite coordinate");
        }
        if (OutsideWorld(mesh.vertices[v].cast<double>(), world_bound_m)) {
          throw ParseError(
              path,
              0,
              "vertex " + std::to_string(v),
              OutsideWorldMessage(mesh.vertices[v].cwiseAbs().maxCoeff(), world_bound_m));
        }
      }
    } else if (element.name == "face") {
      if (!have_vertices) throw ParseError(path, "element 'face' comes before element 'vertex'");
      int indices_property = -1;
      for (size_t i = 0; i < element.properties.size(); ++i) {
        const Property& property = element.properties[i];
        if (property.is_list &&
            (property.name == "vertex_indices" || property.name == "vertex_index")) {
          indices_property = static_cast<int>(i);
        }
      }
      if (indices_property < 0) {
        throw ParseError(path, 0, "face", "no list property 'vertex_indices' or 'vertex_index'");
      }
      if (!IsInteger(element.properties[indices_property].type)) {
        throw ParseError(path, 0, "face", "vertex indices must have an integer type");
      }
      mesh.faces.reserve(static_cast<size_t>(element.count));
      std::vector<uint32_t> polygon;
      for (int64_t f = 0; f < element.count; ++f) {
        for (size_t i = 0; i < element.properties.size(); ++i) {
          const Property& property = element.properties[i];
          if (!property.is_list) {
            cursor.Read(property.type, element.name);
            continue;
          }
          const int64_t count = cursor.ReadCount(property.count_type, element.name);
          if (static_cast<int>(i) != indices_property) {
            for (int64_t k = 0; k < count; ++k) cursor.Read(property.type, element.name);
            continue;
          }
          polygon.clear();
          for (int64_t k = 0; k < count; ++k) {
            const double index = cursor.Read(property.type, element.name);
            // An ASCII body may hold any number here (NaN, 1e300, 2.5), so the check comes before
            // any cast and the message prints the number as read.
            if (!(index >= 0 && index < static_cast<double>(mesh.vertices.size())) ||
                index != std::floor(index)) {
              std::ostringstream shown;
              shown << index;
              throw ParseError(path,
                               0,
                               "face " + std::to_string(f),
                               "vertex index " + shown.str() +
                                   " out of range: not an integer in [0, " +
                                   std::to_string(mesh.vertices.size()) + ")");
            }
            polygon.push_back(static_cast<uint32_t>(index));
          }
          if (polygon.size() < 3) {
            ++local_summary.degenerate_faces_dropped;
            continue;
          }
          if (polygon.size() > 3) ++local_summary.polygons_triangulated;
          for (size_t k = 1; k + 1 < polygon.size(); ++k) {
            const TriangleMesh::Face face = {polygon[0], polygon[k], polygon[k + 1]};
            if (IsDegenerate(mesh, face)) {
              ++local_summary.degenerate_faces_dropped;
            } else {
              mesh.faces.push_back(face);
            }
          }
        }
      }
    } else {
      for (int64_t item = 0; item < element.count; ++item) {
        for (const Property& property : element.properties) {
          const int64_t count =
              property.is_list ? cursor.ReadCount(property.count_type, element.name) : 1;
          for (int64_t k = 0; k < count; ++k) cursor.Read(property.type, element.name);
        }
      }
    }
  }
  if (!have_vertices) throw ParseError(path, "no element 'vertex'");
  if (!cursor.AtEnd()) {
    throw ParseError(path,
                     "data after the last element: the header's counts are smaller than the data");
  }
  if (summary != nullptr) *summary = local_summary;
  return mesh;
}

namespace {

template <typename T>
void Append(std::string* out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // x86-64 and aarch64 are little-endian
  out->append(bytes, sizeof(T));
}

}  // namespace

void WritePly(const std::string& path, const TriangleMesh& mesh) {
  std::string out;
  out += "ply\nformat binary_little_endian 1.0\n";
  out += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\n";
  out += "element face " + std::to_string(mesh.faces.size()) + "\n";
  out += "property list uchar uint vertex_indices\nend_header\n";
  out.reserve(out.size() + mesh.vertices.size() * 12 + mesh.faces.size() * 13);
  for (const Eigen::Vector3f& v : mesh.vertices) {
    Append(&out, v.x());
    Append(&out, v.y());
    Append(&out, v.z());
  }
  for (const TriangleMesh::Face& face : mesh.faces) {
    Append<uint8_t>(&out, 3);
    for (uint32_t index : face) Append(&out, index);
  }
  WriteFileAtomically(path, out);
}

void WritePointCloudPly(const std::string& path,
                        const std::vector<Eigen::Vector3f>& points,
                        const std::vector<PointAttribute>& attributes) {
  for (const PointAttribute& attribute : attributes) {
    NBV_CHECK_EQ(attribute.second.size(), points.size())
        << "WritePointCloudPly: attribute '" << attribute.first << "'";
  }
  std::string out = "ply\nformat binary_little_endian 1.0\n";
  out += "element vertex " + std::to_string(points.size()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\n";
  for (const PointAttribute& attribute : attributes)
    out += "property float " + attribute.first + "\n";
  out += "end_header\n";
  for (size_t i = 0; i < points.size(); ++i) {
    Append(&out, points[i].x());
    Append(&out, points[i].y());
    Append(&out, points[i].z());
    for (const PointAttribute& attribute : attributes) Append(&out, attribute.second[i]);
  }
  WriteFileAtomically(path, out);
}

}  // namespace nbv::geometry
