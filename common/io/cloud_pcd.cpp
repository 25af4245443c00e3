// The one translation unit of swap::io that includes PCL (its PCD reader).
#include "io/cloud_file.hpp"

#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

namespace swap::io {
namespace {

// One value of a PCD field at a point record, whatever its type.
double fieldValue(const std::uint8_t* record, const pcl::PCLPointField& field) {
  const std::uint8_t* p = record + field.offset;
  auto load = [p](auto value) {
    std::memcpy(&value, p, sizeof(value));
    return static_cast<double>(value);
  };
  switch (field.datatype) {
    case pcl::PCLPointField::INT8: return load(std::int8_t{});
    case pcl::PCLPointField::UINT8: return load(std::uint8_t{});
    case pcl::PCLPointField::INT16: return load(std::int16_t{});
    case pcl::PCLPointField::UINT16: return load(std::uint16_t{});
    case pcl::PCLPointField::INT32: return load(std::int32_t{});
    case pcl::PCLPointField::UINT32: return load(std::uint32_t{});
    case pcl::PCLPointField::FLOAT32: return load(float{});
    case pcl::PCLPointField::FLOAT64: return load(double{});
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

// A small file declaring 10^8 points must fail at once, not after PCL or we allocated a gigabyte:
// the data after the header must hold the header's points at `bytes_per_point` at least.
void requireDataFor(const std::string& path, const PcdHeader& header, double bytes_per_point) {
  std::error_code ec;
  const auto file_size = std::filesystem::file_size(path, ec);
  const double body = ec || file_size < header.data_offset ? 0.0 : static_cast<double>(file_size - header.data_offset);
  if (static_cast<double>(header.points) * bytes_per_point > body + 1) {
    throw FormatError("PCD file '" + path + "' declares " + std::to_string(header.points) + " points, more than its " +
                      std::to_string(static_cast<std::uint64_t>(body)) + " bytes of data can hold");
  }
}

// An ASCII body, read here from the checked header rather than by PCL: its header reader goes on
// past DATA and takes a data line that looks like a header line for one (a fuzzed "COUNT ( 1 1 1"
// crashed it), and its body reader counts a line of the wrong length as a point of zeros. Here
// each line must be one point, every element a number.
LabelledCloud readAsciiBody(const std::string& path, const PcdHeader& header, const std::string& label_field) {
  std::size_t elements = 0;
  std::ptrdiff_t x = -1, y = -1, z = -1, label = -1, nx = -1, ny = -1, nz = -1;  // each field's first value
  for (std::size_t i = 0; i < header.fields.size(); ++i) {
    const auto at = static_cast<std::ptrdiff_t>(elements);
    const std::string& name = header.fields[i];
    if (name == "x" && x < 0) x = at;
    if (name == "y" && y < 0) y = at;
    if (name == "z" && z < 0) z = at;
    if (name == label_field && label < 0) label = at;
    if (name == "normal_x" && nx < 0) nx = at;
    if (name == "normal_y" && ny < 0) ny = at;
    if (name == "normal_z" && nz < 0) nz = at;
    elements += header.counts[i];
  }
  if (x < 0 || y < 0 || z < 0) throw FormatError("PCD file '" + path + "' has no x y z fields");
  requireDataFor(path, header, 2.0 * static_cast<double>(elements));  // at least "0 " per value
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(header.data_offset));
  if (!in) throw FormatError("cannot read the data of PCD file '" + path + "'");
  const auto n = static_cast<std::size_t>(header.points);
  LabelledCloud result;
  result.points.reserve(n);
  if (label >= 0) result.labels.reserve(n);
  std::vector<double> values;
  std::string line;
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  for (std::size_t number = 1; result.points.size() < n && std::getline(in, line); ++number) {
    const auto fail = [&](const std::string& what) {
      throw FormatError("PCD file '" + path + "', data line " + std::to_string(number) + ": " + what);
    };
    values.clear();
    for (const char* p = line.c_str();;) {
      while (space(*p)) ++p;
      if (*p == '\0') break;
      char* end = nullptr;
      const double value = std::strtod(p, &end);
      if (end == p || (*end != '\0' && !space(*end))) {
        const char* stop = p;
        while (*stop != '\0' && !space(*stop)) ++stop;
        fail("'" + std::string(p, stop).substr(0, 32) + "' is not a number");
      }
      values.push_back(value);
      p = end;
    }
    if (values.empty()) continue;
    if (values.size() != elements) {
      fail(std::to_string(values.size()) + " values where the header's fields have " + std::to_string(elements));
    }
    result.points.emplace_back(static_cast<float>(values[std::size_t(x)]), static_cast<float>(values[std::size_t(y)]),
                               static_cast<float>(values[std::size_t(z)]));
    if (label >= 0) result.labels.push_back(toLabel(values[std::size_t(label)]));
    if (nx >= 0 && ny >= 0 && nz >= 0)
      result.normals.emplace_back(static_cast<float>(values[std::size_t(nx)]), static_cast<float>(values[std::size_t(ny)]),
                                  static_cast<float>(values[std::size_t(nz)]));
  }
  if (result.points.size() < n) {
    throw FormatError("PCD file '" + path + "' holds " + std::to_string(result.points.size()) +
                      " points, fewer than its header's " + std::to_string(n));
  }
  return result;
}

}  // namespace

LabelledCloud readPcdCloud(const std::string& path, const std::string& label_field) {
  const PcdHeader header = checkPcdHeader(path);  // PCL's reader crashes on some malformed headers
  if (header.data == "ascii") return readAsciiBody(path, header, label_field);
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_index = 0;
  if (reader.readHeader(path, blob, origin, orientation, version, data_type, data_index) < 0) {
    throw FormatError("cannot read the header of PCD file '" + path + "'");
  }
  // PCL's header reader goes on past DATA and takes data that look like a header line for one:
  // what it read must be the header checked above.
  bool same = data_index == header.data_offset && blob.fields.size() == header.fields.size() &&
              static_cast<std::uint64_t>(blob.width) * blob.height == header.points;
  for (std::size_t i = 0; same && i < blob.fields.size(); ++i) {
    same =
        blob.fields[i].name == header.fields[i] && std::max<std::uint32_t>(1, blob.fields[i].count) == header.counts[i];
  }
  if (!same) throw FormatError("PCD file '" + path + "': PCL would read the start of its data as header lines");
  // Bytes a point needs at least, before PCL allocates for them: binary its record; compressed
  // (LZF) data expand at most about 100-fold.
  requireDataFor(
      path, header,
      header.data == "binary" ? static_cast<double>(blob.point_step) : static_cast<double>(blob.point_step) / 100.0);
  if (reader.read(path, blob) < 0) {
    throw FormatError("cannot read PCD file '" + path + "'");
  }
  // No points (a malformed COUNT line, say): PCL's conversion would take the address of element 0
  // of an empty vector.
  if (static_cast<uint64_t>(blob.width) * blob.height == 0) return {};
  // PCL can return fewer data bytes than the header's points need; its conversion would then
  // read past them.
  const double needed = static_cast<double>(blob.width) * blob.height * blob.point_step;
  if (blob.point_step == 0 || static_cast<double>(blob.data.size()) < needed) {
    throw FormatError("PCD file '" + path + "' holds " + std::to_string(blob.data.size()) +
                             " bytes of point data, fewer than its header's " +
                             std::to_string(static_cast<uint64_t>(needed)));
  }
  for (const pcl::PCLPointField& field : blob.fields) {
    if (static_cast<uint64_t>(field.offset) + pcl::getFieldSize(field.datatype) * std::max<uint32_t>(1, field.count) >
        blob.point_step)
      throw FormatError("PCD file '" + path + "': field '" + field.name + "' lies outside its point record");
  }
  const auto find = [&](const std::string& name) -> const pcl::PCLPointField* {
    for (const auto& field : blob.fields)
      if (field.name == name) return &field;
    return nullptr;
  };
  const auto *x = find("x"), *y = find("y"), *z = find("z"), *label = find(label_field);
  const auto *nx = find("normal_x"), *ny = find("normal_y"), *nz = find("normal_z");
  const bool normals = nx != nullptr && ny != nullptr && nz != nullptr;
  if (x == nullptr || y == nullptr || z == nullptr) throw FormatError("PCD file '" + path + "' has no x y z fields");
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  LabelledCloud result;
  result.points.reserve(n);
  if (label != nullptr) result.labels.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* record = blob.data.data() + i * blob.point_step;
    result.points.emplace_back(static_cast<float>(fieldValue(record, *x)), static_cast<float>(fieldValue(record, *y)),
                               static_cast<float>(fieldValue(record, *z)));
    if (label != nullptr) result.labels.push_back(toLabel(fieldValue(record, *label)));
    if (normals)
      result.normals.emplace_back(static_cast<float>(fieldValue(record, *nx)), static_cast<float>(fieldValue(record, *ny)),
                                  static_cast<float>(fieldValue(record, *nz)));
  }
  return result;
}

}  // namespace swap::io
