// PLY files (ascii, binary little and big endian), decoded element by element: the one PLY
// parser of swap, hardened against hostile files (tests/fuzz) and shared by every reader.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace swap::io {

/// A file that is not what it claims to be; the message names the file and the problem.
struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One PLY element with its properties decoded column-wise.
struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<std::string> scalar_names;
  std::vector<std::vector<double>> scalars;  ///< [property][row]
  std::vector<std::string> list_names;
  std::vector<std::vector<std::vector<std::int64_t>>> lists;  ///< [property][row][item]

  /// Column of a scalar property, or null.
  const std::vector<double>* scalar(const std::string& property) const;
  /// Column of a list property, or null.
  const std::vector<std::vector<std::int64_t>>* list(const std::string& property) const;
};

/// A parsed PLY file.
struct PlyData {
  std::vector<PlyElement> elements;
  /// Element by name, or null.
  const PlyElement* element(const std::string& name) const;
};

/// Parses ascii, binary_little_endian and binary_big_endian PLY; `name` is used in errors.
/// Throws FormatError naming the file and the problem (missing header, unknown type, truncated
/// data, counts beyond the data, ...); never allocates more than the data can hold.
PlyData parsePly(const std::string& contents, const std::string& name);
/// parsePly of a file's contents.
PlyData readPly(const std::string& path);

/// The whole file; FormatError ("cannot open <what> file ...") when it cannot be read.
std::string readFile(const std::string& path, const char* what);
/// The extension of a path in lower case, without the dot ("" when there is none).
std::string lowerExtension(const std::string& path);
bool hostIsLittleEndian();

}  // namespace swap::io
