#include "io/ply.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

namespace swap::io {
namespace {

enum class ScalarType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

ScalarType parseType(const std::string& name, const std::string& path) {
  if (name == "char" || name == "int8") return ScalarType::kInt8;
  if (name == "uchar" || name == "uint8") return ScalarType::kUint8;
  if (name == "short" || name == "int16") return ScalarType::kInt16;
  if (name == "ushort" || name == "uint16") return ScalarType::kUint16;
  if (name == "int" || name == "int32") return ScalarType::kInt32;
  if (name == "uint" || name == "uint32") return ScalarType::kUint32;
  if (name == "float" || name == "float32") return ScalarType::kFloat32;
  if (name == "double" || name == "float64") return ScalarType::kFloat64;
  throw FormatError("PLY '" + path + "': unknown property type '" + name + "'");
}

std::size_t typeSize(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
    case ScalarType::kUint8: return 1;
    case ScalarType::kInt16:
    case ScalarType::kUint16: return 2;
    case ScalarType::kInt32:
    case ScalarType::kUint32:
    case ScalarType::kFloat32: return 4;
    case ScalarType::kFloat64: return 8;
  }
  return 1;
}

struct PropertySpec {
  std::string name;
  ScalarType type = ScalarType::kFloat32;
  bool is_list = false;
  ScalarType count_type = ScalarType::kUint8;
  std::size_t column = 0;  // index into scalars or lists of the element
};

struct ElementSpec {
  std::vector<PropertySpec> properties;
};

enum class Encoding { kAscii, kLittle, kBig };

class BinaryCursor {
 public:
  BinaryCursor(const std::string& data, std::size_t pos, bool swap, const std::string& path)
      : data_(data), pos_(pos), swap_(swap), path_(path) {}

  double read(ScalarType type) {
    const std::size_t size = typeSize(type);
    if (pos_ + size > data_.size()) throw FormatError("PLY '" + path_ + "': truncated binary data");
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + pos_, size);
    pos_ += size;
    if (swap_) std::reverse(bytes, bytes + size);
    switch (type) {
      case ScalarType::kInt8: return static_cast<std::int8_t>(bytes[0]);
      case ScalarType::kUint8: return bytes[0];
      case ScalarType::kInt16: return load<std::int16_t>(bytes);
      case ScalarType::kUint16: return load<std::uint16_t>(bytes);
      case ScalarType::kInt32: return load<std::int32_t>(bytes);
      case ScalarType::kUint32: return load<std::uint32_t>(bytes);
      case ScalarType::kFloat32: return load<float>(bytes);
      case ScalarType::kFloat64: return load<double>(bytes);
    }
    return 0.0;
  }
  std::size_t remaining() const { return data_.size() - pos_; }

 private:
  template <typename T>
  static double load(const unsigned char* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return static_cast<double>(value);
  }
  const std::string& data_;
  std::size_t pos_;
  bool swap_;
  const std::string& path_;
};

std::int64_t toListItem(double value, const std::string& path) {
  if (!std::isfinite(value) || std::abs(value) > 9.0e15) {
    throw FormatError("PLY '" + path + "': bad list value");
  }
  return static_cast<std::int64_t>(value);
}

// The header line at `pos`, without its line end; `pos` moves past it.
std::string nextHeaderLine(const std::string& data, std::size_t& pos, const std::string& path) {
  if (pos >= data.size()) throw FormatError("PLY '" + path + "': header has no end_header");
  std::size_t end = data.find('\n', pos);
  if (end == std::string::npos) end = data.size();
  std::string line = data.substr(pos, end - pos);
  pos = end + 1;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

// The rest of a "format" line.
Encoding parseFormat(std::istringstream& words, const std::string& path) {
  std::string format;
  words >> format;
  if (format == "ascii") return Encoding::kAscii;
  if (format == "binary_little_endian") return Encoding::kLittle;
  if (format == "binary_big_endian") return Encoding::kBig;
  throw FormatError("PLY '" + path + "': unknown format '" + format + "'");
}

// The rest of an "element" line: a new element without data yet, and its empty spec.
void addElement(std::istringstream& words, const std::string& line, const std::string& path, PlyData& result,
                std::vector<ElementSpec>& specs) {
  PlyElement element;
  long long count = -1;
  words >> element.name >> count;
  if (element.name.empty() || count < 0) throw FormatError("PLY '" + path + "': bad element line '" + line + "'");
  element.count = static_cast<std::size_t>(count);
  result.elements.push_back(std::move(element));
  specs.emplace_back();
}

// The rest of a "property" line: a column of the last element, and its spec.
void addProperty(std::istringstream& words, const std::string& path, PlyData& result,
                 std::vector<ElementSpec>& specs) {
  if (result.elements.empty()) throw FormatError("PLY '" + path + "': property before element");
  PropertySpec spec;
  std::string type;
  words >> type;
  PlyElement& element = result.elements.back();
  if (type == "list") {
    std::string count_type, item_type;
    words >> count_type >> item_type >> spec.name;
    spec.is_list = true;
    spec.count_type = parseType(count_type, path);
    spec.type = parseType(item_type, path);
    spec.column = element.list_names.size();
    element.list_names.push_back(spec.name);
    element.lists.emplace_back();
  } else {
    spec.type = parseType(type, path);
    words >> spec.name;
    spec.column = element.scalar_names.size();
    element.scalar_names.push_back(spec.name);
    element.scalars.emplace_back();
  }
  if (spec.name.empty()) throw FormatError("PLY '" + path + "': property without name");
  specs.back().properties.push_back(spec);
}

// Header: text lines up to "end_header". Elements (without data) go to `result`, their properties
// to `specs`; `pos` ends where the body begins.
Encoding parseHeader(const std::string& data, const std::string& path, std::size_t& pos, PlyData& result,
                     std::vector<ElementSpec>& specs) {
  if (nextHeaderLine(data, pos, path) != "ply") {
    throw FormatError("'" + path + "' is not a PLY file (no 'ply' magic)");
  }
  Encoding encoding = Encoding::kAscii;
  bool have_format = false;
  while (true) {
    const std::string line = nextHeaderLine(data, pos, path);
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") break;
    if (keyword == "format") {
      encoding = parseFormat(words, path);
      have_format = true;
    } else if (keyword == "element") {
      addElement(words, line, path, result, specs);
    } else if (keyword == "property") {
      addProperty(words, path, result, specs);
    } else {
      throw FormatError("PLY '" + path + "': unexpected header line '" + line + "'");
    }
  }
  if (!have_format) throw FormatError("PLY '" + path + "': missing format line");
  return encoding;
}

double readAsciiValue(std::istringstream& body, const std::string& path) {
  std::string token;
  if (!(body >> token)) throw FormatError("PLY '" + path + "': truncated ascii data");
  try {
    return std::stod(token);
  } catch (const std::exception&) {
    // stod rejects "nan"/"inf" spellings on some inputs; treat anything unparsable as NaN so
    // callers count it as a non-finite point rather than aborting the whole file.
    return std::numeric_limits<double>::quiet_NaN();
  }
}

// The ascii body from `pos` into the columns of `result`'s elements.
void readAsciiBody(const std::string& data, std::size_t pos, const std::string& path,
                   const std::vector<ElementSpec>& specs, PlyData& result) {
  std::istringstream body(data.substr(std::min(pos, data.size())));
  const std::size_t body_bytes = data.size() - std::min(pos, data.size());
  for (std::size_t e = 0; e < result.elements.size(); ++e) {
    PlyElement& element = result.elements[e];
    // An element without properties holds no data, however many rows it declares (a count of
    // 10^18 must not become a loop); otherwise every value takes at least 2 bytes ("0 ").
    if (specs[e].properties.empty()) continue;
    if (element.count > (body_bytes + 1) / (2 * specs[e].properties.size()))
      throw FormatError("PLY '" + path + "': element '" + element.name + "' count exceeds the file size");
    for (std::size_t row = 0; row < element.count; ++row) {
      for (const PropertySpec& spec : specs[e].properties) {
        if (spec.is_list) {
          const double n = readAsciiValue(body, path);
          if (!(n >= 0.0 && n < 1e6)) throw FormatError("PLY '" + path + "': bad list length");
          std::vector<std::int64_t> items(static_cast<std::size_t>(n));
          for (auto& item : items) item = toListItem(readAsciiValue(body, path), path);
          element.lists[spec.column].push_back(std::move(items));
        } else {
          element.scalars[spec.column].push_back(readAsciiValue(body, path));
        }
      }
    }
  }
}

// The binary body from `pos` into the columns of `result`'s elements; `swap`: bytes reversed.
void readBinaryBody(const std::string& data, std::size_t pos, bool swap, const std::string& path,
                    const std::vector<ElementSpec>& specs, PlyData& result) {
  BinaryCursor cursor(data, std::min(pos, data.size()), swap, path);
  for (std::size_t e = 0; e < result.elements.size(); ++e) {
    PlyElement& element = result.elements[e];
    std::size_t min_row_bytes = 0;
    for (const PropertySpec& spec : specs[e].properties) {
      min_row_bytes += spec.is_list ? typeSize(spec.count_type) : typeSize(spec.type);
    }
    if (min_row_bytes == 0) continue;  // no properties: no data, whatever the count says
    // Reject absurd counts before allocating for them.
    if (element.count > cursor.remaining() / min_row_bytes) {
      throw FormatError("PLY '" + path + "': element '" + element.name + "' count exceeds the file size");
    }
    for (auto& column : element.scalars) column.reserve(element.count);
    for (std::size_t row = 0; row < element.count; ++row) {
      for (const PropertySpec& spec : specs[e].properties) {
        if (spec.is_list) {
          const double n = cursor.read(spec.count_type);
          if (!(n >= 0.0) || static_cast<std::size_t>(n) * typeSize(spec.type) > cursor.remaining()) {
            throw FormatError("PLY '" + path + "': truncated list data");
          }
          std::vector<std::int64_t> items(static_cast<std::size_t>(n));
          for (auto& item : items) item = toListItem(cursor.read(spec.type), path);
          element.lists[spec.column].push_back(std::move(items));
        } else {
          element.scalars[spec.column].push_back(cursor.read(spec.type));
        }
      }
    }
  }
}

}  // namespace

bool hostIsLittleEndian() {
  const std::uint16_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

std::string readFile(const std::string& path, const char* what) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw FormatError(std::string("cannot open ") + what + " file '" + path + "'");
  return std::string((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
}

std::string lowerExtension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

const std::vector<double>* PlyElement::scalar(const std::string& property) const {
  for (std::size_t i = 0; i < scalar_names.size(); ++i) {
    if (scalar_names[i] == property) return &scalars[i];
  }
  return nullptr;
}

const std::vector<std::vector<std::int64_t>>* PlyElement::list(const std::string& property) const {
  for (std::size_t i = 0; i < list_names.size(); ++i) {
    if (list_names[i] == property) return &lists[i];
  }
  return nullptr;
}

const PlyElement* PlyData::element(const std::string& name) const {
  for (const PlyElement& e : elements) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

PlyData parsePly(const std::string& data, const std::string& path) {
  PlyData result;
  std::vector<ElementSpec> specs;
  std::size_t pos = 0;
  const Encoding encoding = parseHeader(data, path, pos, result, specs);
  if (encoding == Encoding::kAscii) {
    readAsciiBody(data, pos, path, specs, result);
  } else {
    const bool swap = (encoding == Encoding::kLittle) != hostIsLittleEndian();
    readBinaryBody(data, pos, swap, path, specs, result);
  }
  return result;
}

PlyData readPly(const std::string& path) { return parsePly(readFile(path, "PLY"), path); }

}  // namespace swap::io
