#pragma once

// Reader for symmetric TSPLIB 95 instances (Reinelt, "TSPLIB 95"), distances as integers per the
// spec: EUC_2D, EUC_3D, CEIL_2D, MAN_2D, MAX_2D, ATT, GEO and EXPLICIT (FULL_MATRIX, UPPER_ROW,
// LOWER_ROW, UPPER_DIAG_ROW, LOWER_DIAG_ROW and their column-wise equivalents).

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "tsp/distance_matrix.hpp"

namespace swap::tsp {

/// Malformed or unsupported TSPLIB input; the message names the source, line and keyword.
class TsplibError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A parsed instance.
struct TsplibInstance {
  std::string name;                ///< NAME
  std::string comment;             ///< COMMENT lines joined with "; "
  std::size_t dimension = 0;       ///< DIMENSION
  std::string edge_weight_type;    ///< EDGE_WEIGHT_TYPE, upper case
  std::string edge_weight_format;  ///< EDGE_WEIGHT_FORMAT, upper case ("" unless EXPLICIT)
  /// Node coordinates in file order (z = 0 for 2-D); empty for EXPLICIT instances.
  std::vector<std::array<double, 3>> coords;
  /// Integer TSPLIB distances (stored as double).
  DistanceMatrix distances;
};

/// Parses TSPLIB text; `source` names it in error messages. Throws TsplibError.
TsplibInstance parseTsplib(const std::string& text, const std::string& source = "<text>");

/// Reads and parses a TSPLIB file. Throws TsplibError (also when the file cannot be read).
TsplibInstance readTsplib(const std::string& path);

/// TSPLIB "nint": (int)(x + 0.5), as in the reference code.
long long tsplibNint(double x);

}  // namespace swap::tsp
