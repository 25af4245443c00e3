// Bounds on every sequence and string of swap's messages, checked on receipt by every Reader
// (endpoints.hpp): a sample beyond them is dropped, counted and logged, and never reaches a
// handler. The IDL leaves its sequences unbounded on purpose: a bound in the IDL sets the type's
// maximum serialized size, which Fast DDS preallocates per sample.
#pragma once

#include <cstddef>
#include <string>

namespace swap {
namespace msgs {
namespace sensor { class SegmentedCloud; class CameraView; }
namespace mapping { class MapUpdate; class MapSnapshot; }
namespace semantic { class SemanticMesh; }
namespace planner { class PlanRequest; class PlanResult; }
namespace vehicle { class PathCommand; class VehicleState; }
namespace mission { class MissionCommand; class MissionStatus; }
namespace health { class Heartbeat; }
namespace eval { class EvalMetrics; }
namespace sim { class Clock; }
}  // namespace msgs

namespace dds {

namespace bounds {
inline constexpr std::size_t kCloudPoints = std::size_t(1) << 22;   ///< 4 M points per scan (a 128 x 2048 lidar has 262 k)
inline constexpr std::size_t kMapKeys = std::size_t(1) << 24;       ///< voxels changed by one update
inline constexpr std::size_t kOctreeBytes = std::size_t(512) << 20; ///< serialized map
inline constexpr std::size_t kMeshVertices = std::size_t(1) << 22;
inline constexpr std::size_t kMeshFaces = std::size_t(1) << 23;
inline constexpr std::size_t kHoles = std::size_t(1) << 20;
inline constexpr std::size_t kWaypoints = 100'000;                  ///< per path
inline constexpr std::size_t kSemantics = 65'536;                   ///< ids are 16 bits
inline constexpr std::size_t kTimeline = 100'000;
inline constexpr std::size_t kTrajectory = 1'000'000;               ///< flown path, history samples
inline constexpr std::size_t kText = 65'536;                        ///< any string [bytes]
}  // namespace bounds

/// Why a message exceeds the bounds ("" when it does not). One overload per message type; a
/// type without one (a test's own) is accepted as it is.
template <class Message>
std::string outOfBounds(const Message&) {
  return "";
}
std::string outOfBounds(const msgs::sensor::SegmentedCloud& m);
std::string outOfBounds(const msgs::sensor::CameraView& m);
std::string outOfBounds(const msgs::mapping::MapUpdate& m);
std::string outOfBounds(const msgs::mapping::MapSnapshot& m);
std::string outOfBounds(const msgs::semantic::SemanticMesh& m);
std::string outOfBounds(const msgs::planner::PlanRequest& m);
std::string outOfBounds(const msgs::planner::PlanResult& m);
std::string outOfBounds(const msgs::vehicle::PathCommand& m);
std::string outOfBounds(const msgs::vehicle::VehicleState& m);
std::string outOfBounds(const msgs::mission::MissionCommand& m);
std::string outOfBounds(const msgs::mission::MissionStatus& m);
std::string outOfBounds(const msgs::health::Heartbeat& m);
std::string outOfBounds(const msgs::eval::EvalMetrics& m);
std::string outOfBounds(const msgs::sim::Clock& m);

}  // namespace dds
}  // namespace swap
