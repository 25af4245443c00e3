#include "tsp/tsplib.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "tsp/solver.hpp"

namespace swap::tsp {
namespace {

using ::testing::HasSubstr;

std::string coordInstance(const std::string& type, const std::string& nodes, int dimension) {
  return "NAME : tiny\nCOMMENT : hand made\nTYPE : TSP\nDIMENSION : " + std::to_string(dimension) +
         "\nEDGE_WEIGHT_TYPE : " + type + "\nNODE_COORD_SECTION\n" + nodes + "EOF\n";
}

std::string explicitInstance(const std::string& format, const std::string& weights) {
  return "NAME: m4\nTYPE: TSP\nDIMENSION: 4\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: " + format +
         "\nEDGE_WEIGHT_SECTION\n" + weights + "\nEOF\n";
}

/// Message of the TsplibError thrown by parsing `text` ("" if none).
std::string parseError(const std::string& text) {
  try {
    parseTsplib(text, "case.tsp");
  } catch (const TsplibError& e) {
    return e.what();
  }
  return "";
}

TEST(Tsplib, Euc2dRoundsToNearest) {
  const auto inst = parseTsplib(coordInstance("EUC_2D", "1 0 0\n2 3 4\n3 1 1\n4 1.5 0\n", 4));
  EXPECT_EQ(inst.name, "tiny");
  EXPECT_EQ(inst.comment, "hand made");
  EXPECT_EQ(inst.dimension, 4u);
  ASSERT_EQ(inst.distances.size(), 4u);
  EXPECT_EQ(inst.distances(0, 1), 5.0);
  EXPECT_EQ(inst.distances(0, 2), 1.0);  // sqrt(2) -> 1
  EXPECT_EQ(inst.distances(0, 3), 2.0);  // 1.5 -> 2
  EXPECT_EQ(inst.distances(3, 0), 2.0);
  EXPECT_EQ(inst.coords[3][0], 1.5);
}

TEST(Tsplib, Ceil2dManMaxAndEuc3d) {
  const std::string nodes = "1 0 0\n2 1 1\n3 3 -4\n";
  const auto ceil = parseTsplib(coordInstance("CEIL_2D", nodes, 3));
  EXPECT_EQ(ceil.distances(0, 1), 2.0);
  EXPECT_EQ(ceil.distances(0, 2), 5.0);
  const auto man = parseTsplib(coordInstance("MAN_2D", nodes, 3));
  EXPECT_EQ(man.distances(0, 2), 7.0);
  const auto max = parseTsplib(coordInstance("MAX_2D", nodes, 3));
  EXPECT_EQ(max.distances(0, 2), 4.0);
  const auto euc3 = parseTsplib(coordInstance("EUC_3D", "1 0 0 0\n2 2 3 6\n", 2));
  EXPECT_EQ(euc3.distances(0, 1), 7.0);
}

TEST(Tsplib, AttPseudoEuclidean) {
  const auto inst = parseTsplib(coordInstance("ATT", "1 0 0\n2 10 0\n3 30 10\n4 0 20\n", 4));
  EXPECT_EQ(inst.distances(0, 1), 4.0);   // sqrt(10) = 3.16: nint 3 < r, so 4
  EXPECT_EQ(inst.distances(0, 2), 10.0);  // sqrt(100) = 10 exactly
  EXPECT_EQ(inst.distances(0, 3), 7.0);   // sqrt(40) = 6.32 -> 7
}

TEST(Tsplib, GeoReadsDegreesAndMinutes) {
  // DDD.MM: 10.30 is 10 deg 30 min = 10.5 deg, not 10.3 deg.
  const auto inst = parseTsplib(coordInstance("GEO", "1 10.00 20.00\n2 11.00 20.00\n3 10.30 20.00\n", 3));
  EXPECT_EQ(inst.distances(0, 1), 112.0);  // int(6378.388 * 3.141592 / 180 + 1)
  EXPECT_EQ(inst.distances(0, 2), 56.0);   // half a degree
  EXPECT_EQ(inst.distances(1, 1), 0.0);
}

TEST(Tsplib, GeoBurma14HasKnownOptimum) {
  const std::string nodes =
      "1 16.47 96.10\n2 16.47 94.44\n3 20.09 92.54\n4 22.39 93.37\n5 25.23 97.24\n6 22.00 96.05\n"
      "7 20.47 97.02\n8 17.20 96.29\n9 16.30 97.38\n10 14.05 98.12\n11 16.53 97.38\n12 21.52 95.59\n"
      "13 19.41 97.13\n14 20.09 94.55\n";
  const auto inst = parseTsplib(coordInstance("GEO", nodes, 14));
  SolverParams p;
  p.time_budget_ms = 0.0;
  EXPECT_EQ(solveTour(inst.distances, p).length, 3323.0);  // TSPLIB optimum of burma14
}

TEST(Tsplib, AllExplicitFormatsGiveTheSameMatrix) {
  const std::vector<double> expected{0, 5, 1, 2, 5, 0, 3, 4, 1, 3, 0, 6, 2, 4, 6, 0};
  const std::vector<std::pair<std::string, std::string>> cases{
      {"FULL_MATRIX", "0 5 1 2\n5 0 3 4\n1 3 0 6\n2 4 6 0"},
      {"UPPER_ROW", "5 1 2\n3 4\n6"},
      {"LOWER_ROW", "5\n1 3\n2 4 6"},
      {"UPPER_DIAG_ROW", "0 5 1 2 0 3 4 0 6 0"},  // line breaks need not follow rows
      {"LOWER_DIAG_ROW", "0\n5 0\n1 3 0\n2 4 6 0"},
      {"UPPER_COL", "5 1 3 2 4 6"},
      {"LOWER_COL", "5 1 2 3 4 6"},
      {"UPPER_DIAG_COL", "0 5 0 1 3 0 2 4 6 0"},
      {"LOWER_DIAG_COL", "0 5 1 2 0 3 4 0 6 0"},
  };
  for (const auto& [format, weights] : cases) {
    const auto inst = parseTsplib(explicitInstance(format, weights));
    EXPECT_EQ(inst.edge_weight_format, format);
    EXPECT_EQ(inst.distances.values(), expected) << format;
    EXPECT_TRUE(inst.coords.empty());
  }
}

TEST(Tsplib, ToleratesLayoutVariants) {
  // Lower-case keys, no spaces around ':', CRLF line ends, a DISPLAY_DATA_SECTION, no EOF.
  const std::string text =
      "name:x\r\ntype:TSP\r\ndimension:3\r\nedge_weight_type:EXPLICIT\r\nedge_weight_format:UPPER_ROW\r\n"
      "DISPLAY_DATA_TYPE: TWOD_DISPLAY\r\nEDGE_WEIGHT_SECTION\r\n 1 2\r\n 3\r\nDISPLAY_DATA_SECTION\r\n"
      "1 0 0\r\n2 1 0\r\n3 0 1\r\n";
  const auto inst = parseTsplib(text);
  EXPECT_EQ(inst.name, "x");
  EXPECT_EQ(inst.distances(1, 2), 3.0);
}

TEST(Tsplib, ErrorsNameLineAndKey) {
  std::string msg = parseError("NAME: a\nTYPE: TSP\nEDGE_WEIGHT_TYPE: EUC_2D\nNODE_COORD_SECTION\n1 0 0\nEOF\n");
  EXPECT_THAT(msg, HasSubstr("case.tsp:4: NODE_COORD_SECTION"));
  EXPECT_THAT(msg, HasSubstr("DIMENSION"));

  msg = parseError(coordInstance("EUC_2D", "1 0 0\n2 3.0 abc\n", 2));
  EXPECT_THAT(msg, HasSubstr("case.tsp:8: NODE_COORD_SECTION"));
  EXPECT_THAT(msg, HasSubstr("'abc'"));

  msg = parseError(coordInstance("EUC_2D", "1 0 0\n2 1 1\n3 2 2\n", 4));
  EXPECT_THAT(msg, HasSubstr("has 3 nodes, DIMENSION is 4"));

  msg = parseError(coordInstance("EUC_2D", "1 0 0\n5 1 1\n", 2));
  EXPECT_THAT(msg, HasSubstr("node index 5"));

  msg = parseError(coordInstance("EUC_2D", "1 0 0\n1 1 1\n", 2));
  EXPECT_THAT(msg, HasSubstr("given twice"));

  msg = parseError(coordInstance("EUC_2D", "1 0\n2 1 1\n", 2));
  EXPECT_THAT(msg, HasSubstr("case.tsp:7"));

  msg = parseError("NAME: a\nFOO: bar\n");
  EXPECT_THAT(msg, HasSubstr("case.tsp:2: FOO: unknown keyword"));

  msg = parseError("NAME: a\nTYPE: ATSP\n");
  EXPECT_THAT(msg, HasSubstr("case.tsp:2: TYPE"));
  EXPECT_THAT(msg, HasSubstr("ATSP"));

  msg = parseError(coordInstance("XRAY1", "1 0 0\n", 1));
  EXPECT_THAT(msg, HasSubstr("EDGE_WEIGHT_TYPE: unsupported edge weight type 'XRAY1'"));

  msg = parseError("NAME: a\nDIMENSION: 2\n1 2 3\n");
  EXPECT_THAT(msg, HasSubstr("case.tsp:3"));
  EXPECT_THAT(msg, HasSubstr("outside a data section"));

  msg = parseError("NAME: a\nDIMENSION: -3\n");
  EXPECT_THAT(msg, HasSubstr("case.tsp:2: DIMENSION"));

  msg = parseError("NAME: a\nDIMENSION: 3\n");
  EXPECT_THAT(msg, HasSubstr("EDGE_WEIGHT_TYPE is missing"));
}

TEST(Tsplib, ExplicitErrors) {
  std::string msg = parseError(explicitInstance("UPPER_ROW", "5 1 2\n3 4\n6 7"));
  EXPECT_THAT(msg, HasSubstr("case.tsp:9: EDGE_WEIGHT_SECTION"));
  EXPECT_THAT(msg, HasSubstr("more than the 6 weights"));

  msg = parseError(explicitInstance("UPPER_ROW", "5 1 2\n3 4"));
  EXPECT_THAT(msg, HasSubstr("has 5 weights"));
  EXPECT_THAT(msg, HasSubstr("needs 6"));

  msg = parseError(explicitInstance("FULL_MATRIX", "0 5 1 2\n5 0 3 4\n1 3 0 6\n2 4 9 0"));
  EXPECT_THAT(msg, HasSubstr("asymmetric"));

  msg = parseError(explicitInstance("UPPER_ROW", "5 1 -2\n3 4\n6"));
  EXPECT_THAT(msg, HasSubstr("negative"));

  msg = parseError(explicitInstance("UPPER_TRIANGLE", "5 1 2\n3 4\n6"));
  EXPECT_THAT(msg, HasSubstr("EDGE_WEIGHT_FORMAT: unsupported edge weight format"));

  msg = parseError("NAME: a\nDIMENSION: 2\nEDGE_WEIGHT_TYPE: EUC_2D\nEDGE_WEIGHT_SECTION\n1\n");
  EXPECT_THAT(msg, HasSubstr("case.tsp:4: EDGE_WEIGHT_SECTION: EDGE_WEIGHT_TYPE must be EXPLICIT"));
}

TEST(Tsplib, MissingFile) {
  try {
    readTsplib("/nonexistent/x.tsp");
    FAIL() << "no error for a missing file";
  } catch (const TsplibError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/x.tsp: cannot open file"));
  }
}

TEST(Tsplib, Nint) {
  EXPECT_EQ(tsplibNint(2.5), 3);
  EXPECT_EQ(tsplibNint(2.49), 2);
  EXPECT_EQ(tsplibNint(0.0), 0);
}

}  // namespace
}  // namespace swap::tsp
