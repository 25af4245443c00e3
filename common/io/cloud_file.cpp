#include "io/cloud_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <utility>

namespace swap::io {

LabelledCloud readPlyCloud(const std::string& path, const std::string& label_field) {
  const PlyData data = readPly(path);
  const PlyElement* vertex = data.element("vertex");
  if (vertex == nullptr) throw FormatError("PLY '" + path + "' has no vertex element");
  const auto* x = vertex->scalar("x");
  const auto* y = vertex->scalar("y");
  const auto* z = vertex->scalar("z");
  if (x == nullptr || y == nullptr || z == nullptr) throw FormatError("PLY '" + path + "': vertex lacks x y z");
  LabelledCloud cloud;
  cloud.points.reserve(vertex->count);
  for (std::size_t i = 0; i < vertex->count; ++i)
    cloud.points.emplace_back(static_cast<float>((*x)[i]), static_cast<float>((*y)[i]), static_cast<float>((*z)[i]));
  if (const auto* label = vertex->scalar(label_field)) {
    cloud.labels.reserve(vertex->count);
    for (double value : *label) cloud.labels.push_back(toLabel(value));
  }
  const auto *nx = vertex->scalar("nx"), *ny = vertex->scalar("ny"), *nz = vertex->scalar("nz");
  if (nx != nullptr && ny != nullptr && nz != nullptr) {
    cloud.normals.reserve(vertex->count);
    for (std::size_t i = 0; i < vertex->count; ++i)
      cloud.normals.emplace_back(static_cast<float>((*nx)[i]), static_cast<float>((*ny)[i]), static_cast<float>((*nz)[i]));
  }
  return cloud;
}

namespace {

// Column names of an XYZ header line ("x y z nx ny nz label", CloudCompare's "//X Y Z R G B"),
// lower-cased; empty when the line holds a number (data, or an error the caller reports).
std::vector<std::string> headerNames(std::string line) {
  const auto first = line.find_first_not_of(" \t");
  if (first != std::string::npos && line.compare(first, 2, "//") == 0) line.erase(first, 2);
  std::istringstream words(line);
  std::vector<std::string> names;
  for (std::string word; words >> word;) {
    char* end = nullptr;
    std::strtod(word.c_str(), &end);
    if (*end == '\0') return {};  // a number, "nan" and "inf" included
    if (!std::isalpha(static_cast<unsigned char>(word[0])) && word[0] != '_') return {};
    std::transform(word.begin(), word.end(), word.begin(), [](unsigned char c) { return std::tolower(c); });
    names.push_back(word);
  }
  return names;
}

// Where each meaning sits: from the header's names, else by the column count.
struct XyzColumns {
  std::size_t count = 0;
  int x = 0, y = 1, z = 2, nx = -1, label = -1;  // nx, ny, nz consecutive
  int triple = -1;                               // 6 or 7 unnamed columns: normals or colours, decided by the data
};

XyzColumns namedColumns(const std::vector<std::string>& names, const std::string& label_field, const std::string& file) {
  XyzColumns c;
  c.count = names.size();
  const auto at = [&](std::initializer_list<const char*> options) {
    for (const char* o : options)
      if (const auto it = std::find(names.begin(), names.end(), o); it != names.end())
        return static_cast<int>(it - names.begin());
    return -1;
  };
  c.x = at({"x"}), c.y = at({"y"}), c.z = at({"z"});
  if (c.x < 0 || c.y < 0 || c.z < 0) throw FormatError("XYZ '" + file + "': its header names no x, y and z columns");
  const int nx = at({"nx", "normal_x"}), ny = at({"ny", "normal_y"}), nz = at({"nz", "normal_z"});
  if (nx >= 0 && ny == nx + 1 && nz == nx + 2) c.nx = nx;
  std::string wanted = label_field;
  std::transform(wanted.begin(), wanted.end(), wanted.begin(), [](unsigned char ch) { return std::tolower(ch); });
  c.label = at({wanted.c_str()});
  return c;
}

XyzColumns countedColumns(std::size_t count, const std::string& file, std::size_t line_no) {
  XyzColumns c;
  c.count = count;
  if (count == 4 || count == 7) c.label = static_cast<int>(count) - 1;
  if (count == 6 || count == 7) c.triple = 3;
  if (count != 3 && count != 4 && count != 6 && count != 7)
    throw FormatError("XYZ '" + file + "', line " + std::to_string(line_no) + ": expected 3, 4, 6 or 7 columns " +
                      "(x y z [nx ny nz | r g b] [label], or a header line naming them), got " + std::to_string(count));
  return c;
}

}  // namespace

LabelledCloud parseXyzCloud(const std::string& contents, const std::string& name, const std::string& label_field) {
  std::istringstream in(contents);
  std::string line;
  std::size_t line_no = 0;
  std::optional<XyzColumns> columns;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    ++line_no;
    if (!columns && rows.empty()) {  // the first line with content may name the columns
      const auto names = headerNames(line.substr(0, line.find('#')));
      if (!names.empty()) {
        columns = namedColumns(names, label_field, name);
        continue;
      }
    }
    line = line.substr(0, line.find('#'));
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream words(line);
    std::vector<double> values;
    for (std::string word; words >> word;) {
      char* end = nullptr;
      const double v = std::strtod(word.c_str(), &end);
      if (end == word.c_str() || *end != '\0')
        throw FormatError("XYZ '" + name + "', line " + std::to_string(line_no) + ": '" + word.substr(0, 32) +
                          "' is not a number");
      values.push_back(v);
    }
    if (values.empty()) continue;
    if (!columns) columns = countedColumns(values.size(), name, line_no);
    if (values.size() != columns->count)
      throw FormatError("XYZ '" + name + "', line " + std::to_string(line_no) + ": expected " +
                        std::to_string(columns->count) + " columns, got " + std::to_string(values.size()));
    rows.push_back(std::move(values));
  }
  LabelledCloud cloud;
  if (!columns) return cloud;
  // Three unnamed columns after x y z: normals when every row's are of unit length or any is
  // negative (unnormalised normals); else colours (0..1 or 0..255), which are not used.
  int nx = columns->nx;
  if (columns->triple >= 0) {
    const auto t = static_cast<std::size_t>(columns->triple);
    const bool unit = std::all_of(rows.begin(), rows.end(), [&](const std::vector<double>& r) {
      return std::abs(std::sqrt(r[t] * r[t] + r[t + 1] * r[t + 1] + r[t + 2] * r[t + 2]) - 1.0) < 0.05;
    });
    const bool negative = std::any_of(rows.begin(), rows.end(), [&](const std::vector<double>& r) {
      return r[t] < 0 || r[t + 1] < 0 || r[t + 2] < 0;
    });
    if (unit || negative) nx = columns->triple;
  }
  cloud.points.reserve(rows.size());
  for (const auto& r : rows) {
    cloud.points.emplace_back(static_cast<float>(r[static_cast<std::size_t>(columns->x)]),
                              static_cast<float>(r[static_cast<std::size_t>(columns->y)]),
                              static_cast<float>(r[static_cast<std::size_t>(columns->z)]));
    if (nx >= 0) {
      const auto n = static_cast<std::size_t>(nx);
      cloud.normals.emplace_back(static_cast<float>(r[n]), static_cast<float>(r[n + 1]), static_cast<float>(r[n + 2]));
    }
    if (columns->label >= 0) cloud.labels.push_back(toLabel(r[static_cast<std::size_t>(columns->label)]));
  }
  return cloud;
}

std::int64_t toLabel(double value) {
  return std::isfinite(value) && std::abs(value) < 9.0e15 ? static_cast<std::int64_t>(value) : -1;
}

PcdHeader checkPcdHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError("cannot open PCD file '" + path + "'");
  const auto fail = [&](int line, const std::string& what) {
    throw FormatError("PCD file '" + path + "', header line " + std::to_string(line) + ": " + what);
  };
  // Keys in the order the format defines; VERSION, COUNT and VIEWPOINT may be absent.
  const std::vector<std::pair<std::string, bool>> keys = {{"VERSION", false}, {"FIELDS", true}, {"SIZE", true},
                                                          {"TYPE", true},     {"COUNT", false}, {"WIDTH", true},
                                                          {"HEIGHT", true},   {"VIEWPOINT", false}, {"POINTS", true},
                                                          {"DATA", true}};
  std::size_t next = 0, fields = 0;
  std::uint64_t width = 0, height = 0;
  PcdHeader header;
  std::string line;
  for (int number = 1; number <= 64 && std::getline(in, line); ++number) {
    if (line.size() > 4096) fail(number, "longer than 4096 bytes");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    std::vector<std::string> values;
    for (std::string v; words >> v;) values.push_back(v);
    while (next < keys.size() && keys[next].first != key && !keys[next].second) ++next;
    if (next == keys.size() || keys[next].first != key)
      fail(number, "'" + key.substr(0, 32) + "' where " + (next < keys.size() ? keys[next].first : "the data") + " belongs");
    ++next;
    const auto whole = [&](const std::string& v, std::uint64_t max) {
      if (v.empty() || v.size() > 12 || !std::all_of(v.begin(), v.end(), [](unsigned char c) { return std::isdigit(c); }))
        fail(number, key + ": '" + v.substr(0, 32) + "' is not a whole number");
      const auto n = std::stoull(v);
      if (n > max) fail(number, key + ": " + v + " is more than " + std::to_string(max));
      return n;
    };
    if (key == "FIELDS") {
      fields = values.size();
      if (fields == 0 || fields > 256) fail(number, "FIELDS needs 1 to 256 names");
      header.fields = values;
      header.counts.assign(fields, 1);
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      if (values.size() != fields) fail(number, key + " has " + std::to_string(values.size()) + " entries for " + std::to_string(fields) + " fields");
      for (std::size_t i = 0; i < values.size(); ++i) {
        const std::string& v = values[i];
        if (key == "SIZE" && v != "1" && v != "2" && v != "4" && v != "8") fail(number, "SIZE must be 1, 2, 4 or 8");
        if (key == "TYPE" && v != "I" && v != "U" && v != "F") fail(number, "TYPE must be I, U or F");
        if (key == "COUNT") {
          header.counts[i] = static_cast<std::uint32_t>(whole(v, 1u << 16));
          if (header.counts[i] == 0) fail(number, "COUNT must be >= 1");
        }
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (values.size() != 1) fail(number, key + " needs one value");
      const auto n = whole(values[0], std::uint64_t(1) << 32);
      if (key == "WIDTH") width = n;
      if (key == "HEIGHT") height = n;
      if (key == "POINTS" && n != width * height) fail(number, "POINTS is not WIDTH x HEIGHT");
      header.points = width * height;
    } else if (key == "VIEWPOINT") {
      if (values.size() != 7) fail(number, "VIEWPOINT needs 7 values");
    } else if (key == "DATA") {
      if (values.size() != 1 || (values[0] != "ascii" && values[0] != "binary" && values[0] != "binary_compressed"))
        fail(number, "DATA must be ascii, binary or binary_compressed");
      header.data = values[0];
      std::streamoff at = in.tellg();
      if (at < 0) {  // the DATA line ends the file
        in.clear();
        in.seekg(0, std::ios::end);
        at = in.tellg();
      }
      header.data_offset = static_cast<std::uint64_t>(std::max<std::streamoff>(at, 0));
      return header;
    }
  }
  throw FormatError("PCD file '" + path + "': no complete header (FIELDS ... DATA) in its first 64 lines");
}

LabelledCloud readCloudFile(const std::string& path, const std::string& label_field) {
  const std::string ext = lowerExtension(path);
  if (ext == "ply") return readPlyCloud(path, label_field);
  if (ext == "pcd") return readPcdCloud(path, label_field);
  if (ext == "xyz" || ext == "txt" || ext == "pwn") return parseXyzCloud(readFile(path, "XYZ"), path, label_field);
  throw FormatError("unsupported cloud file '" + path + "' (expected .ply, .pcd, .xyz or .pwn)");
}

std::vector<std::size_t> selectIndices(const LabelledCloud& cloud, std::optional<std::int64_t> label,
                                       std::size_t* dropped_non_finite) {
  if (label.has_value() && !cloud.hasLabels()) {
    throw FormatError("a label was requested but the cloud has no label field");
  }
  std::vector<std::size_t> selected;
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (label.has_value() && cloud.labels[i] != *label) continue;
    if (!cloud.points[i].allFinite()) {
      ++dropped;
      continue;
    }
    selected.push_back(i);
  }
  if (dropped_non_finite != nullptr) *dropped_non_finite = dropped;
  return selected;
}

std::vector<Eigen::Vector3f> selectPoints(const LabelledCloud& cloud, std::optional<std::int64_t> label,
                                          std::size_t* dropped_non_finite) {
  std::vector<Eigen::Vector3f> selected;
  for (const std::size_t i : selectIndices(cloud, label, dropped_non_finite)) selected.push_back(cloud.points[i]);
  return selected;
}

}  // namespace swap::io
