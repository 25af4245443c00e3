// What a received sample of each swap type must satisfy before any handler sees it, checked by
// every Reader (endpoints.hpp) in three steps: the payload is at most maxWireBytes<T>() (before
// it is decoded), its CDR bytes are well-formed (the generated wire check: lengths that fit,
// booleans 0 or 1, declared enum values, UTF-8 strings), and the decoded message is
// invalid(m) == "": sequences within the bounds below, finite numbers wherever the IDL means a
// quantity, indices that point inside their sequences. A sample that fails is dropped, counted
// per topic and sender (rejections.hpp) and never reaches a handler.
//
// The IDL leaves its sequences unbounded on purpose: a bound in the IDL sets the type's maximum
// serialized size, which Fast DDS preallocates per sample.
#pragma once

#include <cstddef>
#include <cstdint>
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
inline constexpr std::size_t kOctreeBytes = std::size_t(256) << 20; ///< serialized map
inline constexpr std::size_t kMeshVertices = std::size_t(1) << 22;
inline constexpr std::size_t kMeshFaces = std::size_t(1) << 23;
inline constexpr std::size_t kHoles = std::size_t(1) << 20;
inline constexpr std::size_t kWaypoints = 100'000;                  ///< per path
inline constexpr std::size_t kSemantics = 65'536;                   ///< ids are 16 bits
inline constexpr std::size_t kTimeline = 100'000;
inline constexpr std::size_t kTrajectory = 1'000'000;               ///< flown path, history samples
inline constexpr std::size_t kRejections = 64;                      ///< rejection counters in a heartbeat
inline constexpr std::size_t kHeard = 64;                           ///< services a heartbeat lists as heard
inline constexpr std::size_t kText = 65'536;                        ///< any string [bytes]
}  // namespace bounds

/// The largest serialized sample of a type that can be within the bounds [bytes]; larger
/// payloads are refused before they are decoded. Types of tests and benchmarks: 256 MiB.
template <class Message>
uint32_t maxWireBytes() {
  return 256u << 20;
}
template <> uint32_t maxWireBytes<msgs::sensor::SegmentedCloud>();
template <> uint32_t maxWireBytes<msgs::sensor::CameraView>();
template <> uint32_t maxWireBytes<msgs::mapping::MapUpdate>();
template <> uint32_t maxWireBytes<msgs::mapping::MapSnapshot>();
template <> uint32_t maxWireBytes<msgs::semantic::SemanticMesh>();
template <> uint32_t maxWireBytes<msgs::planner::PlanRequest>();
template <> uint32_t maxWireBytes<msgs::planner::PlanResult>();
template <> uint32_t maxWireBytes<msgs::vehicle::PathCommand>();
template <> uint32_t maxWireBytes<msgs::vehicle::VehicleState>();
template <> uint32_t maxWireBytes<msgs::mission::MissionCommand>();
template <> uint32_t maxWireBytes<msgs::mission::MissionStatus>();
template <> uint32_t maxWireBytes<msgs::health::Heartbeat>();
template <> uint32_t maxWireBytes<msgs::eval::EvalMetrics>();
template <> uint32_t maxWireBytes<msgs::sim::Clock>();

/// Why a decoded message is not one swap accepts ("" when it is). One overload per message
/// type; a type without one (a test's own) is accepted as it is.
template <class Message>
std::string invalid(const Message&) {
  return "";
}
std::string invalid(const msgs::sensor::SegmentedCloud& m);
std::string invalid(const msgs::sensor::CameraView& m);
std::string invalid(const msgs::mapping::MapUpdate& m);
std::string invalid(const msgs::mapping::MapSnapshot& m);
std::string invalid(const msgs::semantic::SemanticMesh& m);
std::string invalid(const msgs::planner::PlanRequest& m);
std::string invalid(const msgs::planner::PlanResult& m);
std::string invalid(const msgs::vehicle::PathCommand& m);
std::string invalid(const msgs::vehicle::VehicleState& m);
std::string invalid(const msgs::mission::MissionCommand& m);
std::string invalid(const msgs::mission::MissionStatus& m);
std::string invalid(const msgs::health::Heartbeat& m);
std::string invalid(const msgs::eval::EvalMetrics& m);
std::string invalid(const msgs::sim::Clock& m);

}  // namespace dds
}  // namespace swap
