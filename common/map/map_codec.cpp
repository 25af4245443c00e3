#include "map/map_codec.hpp"

#include "core/crc32.hpp"
#include "core/file.hpp"
#include "map/octree_access.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace swap::map {
namespace {

constexpr unsigned kTreeDepth = 16;
constexpr char kDeltaMagic[4] = {'S', 'W', 'M', 'D'};
constexpr uint8_t kDeltaVersion = 1;
constexpr char kContainerMagic[8] = {'S', 'W', 'A', 'P', 'M', 'A', 'P', '1'};
constexpr size_t kContainerHeader = 8 + 8 + 4;  // magic, payload size, crc

// ---- little-endian byte helpers ----
void putU32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
}
void putU64(std::vector<uint8_t>& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(uint8_t(v >> (8 * i)));
}
uint32_t getU32(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(p[i]) << (8 * i);
  return v;
}
uint64_t getU64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= uint64_t(p[i]) << (8 * i);
  return v;
}
void putVarint(std::vector<uint8_t>& out, uint64_t v) {
  while (v >= 0x80) {
    out.push_back(uint8_t(v | 0x80));
    v >>= 7;
  }
  out.push_back(uint8_t(v));
}

/// Bounded reader that throws MapCodecError with the offset on overrun.
class Reader {
 public:
  Reader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  size_t offset() const { return pos_; }
  size_t remaining() const { return size_ - pos_; }
  const uint8_t* take(size_t n, const char* what) {
    if (n > remaining()) fail(std::string("truncated while reading ") + what);
    const uint8_t* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  uint8_t u8(const char* what) { return *take(1, what); }
  uint64_t varint(const char* what) {
    uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      const uint8_t b = u8(what);
      v |= uint64_t(b & 0x7F) << shift;
      if ((b & 0x80) == 0) return v;
    }
    fail(std::string("varint too long in ") + what);
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw MapCodecError("map delta: " + why + " at byte " + std::to_string(pos_));
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

// ---- OctoMap stream header and structural validation ----
struct StreamHeader {
  bool binary = false;
  std::string id;
  double resolution = 0.0;
  size_t body_offset = 0;
};

StreamHeader parseHeader(const uint8_t* data, size_t size) {
  static const std::string kBinary = "# Octomap OcTree binary file";
  static const std::string kFull = "# Octomap OcTree file";
  constexpr size_t kMaxHeader = 4096;
  StreamHeader h;
  size_t pos = 0;
  const auto next_line = [&](std::string& line) {
    const size_t limit = std::min(size, kMaxHeader);
    size_t end = pos;
    while (end < limit && data[end] != '\n') ++end;
    if (end >= limit) return false;
    line.assign(reinterpret_cast<const char*>(data + pos), end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = end + 1;
    return true;
  };
  std::string line;
  if (!next_line(line)) throw MapCodecError("octree stream: no header line (empty, truncated or not an OctoMap file)");
  if (line.compare(0, kBinary.size(), kBinary) == 0) {
    h.binary = true;
  } else if (line.compare(0, kFull.size(), kFull) == 0) {
    h.binary = false;
  } else {
    throw MapCodecError("octree stream: first line is not an OctoMap header");
  }
  bool have_res = false;
  while (true) {
    if (!next_line(line)) throw MapCodecError("octree stream: header has no 'data' line (truncated?)");
    if (line.empty() || line[0] == '#') continue;
    std::istringstream tokens(line);
    std::string key;
    tokens >> key;
    if (key == "data") break;
    if (key == "id") {
      tokens >> h.id;
    } else if (key == "res") {
      if (!(tokens >> h.resolution)) throw MapCodecError("octree stream: unreadable 'res' value");
      have_res = true;
    }  // "size" and unknown keys are informational, as in OctoMap
  }
  if (h.id != "OcTree") throw MapCodecError("octree stream: tree type '" + h.id + "' is not OcTree");
  if (!have_res || !std::isfinite(h.resolution) || h.resolution <= 0.0) {
    throw MapCodecError("octree stream: missing or invalid resolution");
  }
  h.body_offset = pos;
  return h;
}

/// Walks the node stream like OctoMap's reader would, with a depth limit and bounds checks, so
/// the real reader only ever sees well-formed input (it has neither).
class BodyValidator {
 public:
  BodyValidator(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  void binaryNode(unsigned depth) {
    const uint8_t* bytes = take(2);
    bool inner[8];
    for (unsigned i = 0; i < 8; ++i) {
      // Two bits per child: 01 free leaf, 10 occupied leaf, 11 inner node, 00 none.
      inner[i] = ((bytes[i / 4] >> (2 * (i % 4))) & 3u) == 3u;
      if (inner[i] && depth + 1 >= kTreeDepth) fail("inner node below the finest level");
    }
    // OctoMap reads grandchildren after the whole child mask, in child order.
    for (unsigned i = 0; i < 8; ++i) {
      if (inner[i]) binaryNode(depth + 1);
    }
  }

  void fullNode(unsigned depth) {
    const uint8_t* bytes = take(5);
    float value;
    std::memcpy(&value, bytes, sizeof(value));
    if (!std::isfinite(value)) fail("non-finite log-odds value");
    const uint8_t children = bytes[4];
    if (children != 0 && depth >= kTreeDepth) fail("children below the finest level");
    for (unsigned i = 0; i < 8; ++i) {
      if (children & (1u << i)) fullNode(depth + 1);
    }
  }

  void expectEnd() const {
    if (pos_ != size_) fail(std::to_string(size_ - pos_) + " trailing bytes after the tree");
  }

 private:
  const uint8_t* take(size_t n) {
    if (n > size_ - pos_) fail("node stream truncated");
    const uint8_t* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw MapCodecError("octree stream: " + why + " (body byte " + std::to_string(pos_) + ")");
  }

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

// ---- leaf intervals in Morton order, for comparison ----
struct Interval {
  uint64_t begin;
  uint64_t length;
  VoxelClass cls;
  float log_odds;
};

void addIntervals(const octomap::OcTree& tree, const octomap::OcTreeKey& first, unsigned depth, VoxelClass cls,
                  float value, const KeyBox* box, std::vector<Interval>& out) {
  const int size = 1 << (kTreeDepth - depth);
  if (box != nullptr) {
    bool inside = true;
    for (int i = 0; i < 3; ++i) {
      const int lo = first[i];
      const int hi = lo + size - 1;
      if (hi < box->min[i] || lo > box->max[i]) return;  // disjoint
      if (lo < box->min[i] || hi > box->max[i]) inside = false;
    }
    if (!inside) {  // straddles the box: split (depth < 16 here, a single voxel is in or out)
      const int half = size / 2;
      for (unsigned c = 0; c < 8; ++c) {
        octomap::OcTreeKey child = first;
        if (c & 1) child[0] = octomap::key_type(child[0] + half);
        if (c & 2) child[1] = octomap::key_type(child[1] + half);
        if (c & 4) child[2] = octomap::key_type(child[2] + half);
        addIntervals(tree, child, depth + 1, cls, value, box, out);
      }
      return;
    }
  }
  out.push_back({morton::encode(first), uint64_t(1) << (3 * (kTreeDepth - depth)), cls, value});
}

std::vector<Interval> leafIntervals(const octomap::OcTree& tree, const KeyBox* box) {
  std::vector<Interval> out;
  if (tree.getRoot() == nullptr) return out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    addIntervals(tree, it.getIndexKey(), it.getDepth(), classOf(tree, &*it), it->getLogOdds(), box, out);
  }
  std::sort(out.begin(), out.end(), [](const Interval& a, const Interval& b) { return a.begin < b.begin; });
  return out;
}

// ---- files ----
std::string errnoText() { return std::strerror(errno); }

void writeFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes) {
  try {
    core::writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  } catch (const core::FileError& e) {
    throw MapCodecError(e.what());
  }
}

std::vector<uint8_t> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapCodecError("load " + path + ": cannot open: " + errnoText());
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw MapCodecError("load " + path + ": read error");
  return bytes;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::vector<uint8_t> encodeDelta(const MapDelta& delta, DeltaEncoding encoding) {
  if (!std::isfinite(delta.resolution) || delta.resolution <= 0.0) {
    throw MapCodecError("map delta: resolution must be finite and > 0");
  }
  if (delta.voxels.size() > 0xFFFFFFFFu) throw MapCodecError("map delta: too many voxels");
  std::vector<std::pair<uint64_t, const VoxelChange*>> sorted;
  sorted.reserve(delta.voxels.size());
  for (const VoxelChange& v : delta.voxels) sorted.emplace_back(morton::encode(v.key), &v);
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = 1; i < sorted.size(); ++i) {
    if (sorted[i].first == sorted[i - 1].first) throw MapCodecError("map delta: duplicate voxel key");
  }

  std::vector<uint8_t> out;
  out.reserve(24 + sorted.size() * (encoding == DeltaEncoding::kClass ? 3 : 7));
  out.insert(out.end(), std::begin(kDeltaMagic), std::end(kDeltaMagic));
  out.push_back(kDeltaVersion);
  out.push_back(uint8_t(encoding));
  uint64_t res_bits;
  std::memcpy(&res_bits, &delta.resolution, sizeof(res_bits));
  putU64(out, res_bits);
  putU32(out, uint32_t(sorted.size()));
  uint64_t previous = 0;
  for (const auto& [code, v] : sorted) {
    putVarint(out, code - previous);
    previous = code;
    if (encoding == DeltaEncoding::kClass) {
      out.push_back(uint8_t(v->cls));
    } else {
      // Unknown travels as NaN: "delete this voxel".
      const float value = v->cls == VoxelClass::kUnknown ? std::numeric_limits<float>::quiet_NaN() : v->log_odds;
      if (v->cls != VoxelClass::kUnknown && !std::isfinite(value)) {
        throw MapCodecError("map delta: non-finite log-odds for a known voxel");
      }
      uint32_t bits;
      std::memcpy(&bits, &value, sizeof(bits));
      putU32(out, bits);
    }
  }
  putU32(out, core::crc32(out.data(), out.size()));
  return out;
}

MapDelta decodeDelta(const uint8_t* data, size_t size) {
  if (data == nullptr && size != 0) throw MapCodecError("map delta: null data");
  constexpr size_t kFixed = 4 + 1 + 1 + 8 + 4 + 4;
  if (size < kFixed) throw MapCodecError("map delta: " + std::to_string(size) + " bytes is shorter than the header");
  if (std::memcmp(data, kDeltaMagic, 4) != 0) throw MapCodecError("map delta: bad magic");
  if (core::crc32(data, size - 4) != getU32(data + size - 4)) {
    throw MapCodecError("map delta: checksum mismatch (corrupt or truncated)");
  }
  Reader r(data, size - 4);
  r.take(4, "magic");
  const uint8_t version = r.u8("version");
  if (version != kDeltaVersion) r.fail("unsupported version " + std::to_string(version));
  const uint8_t enc = r.u8("encoding");
  if (enc > uint8_t(DeltaEncoding::kClass)) r.fail("unknown encoding " + std::to_string(enc));
  const auto encoding = DeltaEncoding(enc);
  MapDelta delta;
  const uint64_t res_bits = getU64(r.take(8, "resolution"));
  std::memcpy(&delta.resolution, &res_bits, sizeof(res_bits));
  if (!std::isfinite(delta.resolution) || delta.resolution <= 0.0) r.fail("invalid resolution");
  const uint32_t count = getU32(r.take(4, "count"));
  const size_t min_entry = encoding == DeltaEncoding::kClass ? 2 : 5;
  if (uint64_t(count) * min_entry > r.remaining()) r.fail("count " + std::to_string(count) + " exceeds the payload");
  delta.voxels.reserve(count);
  uint64_t code = 0;
  for (uint32_t i = 0; i < count; ++i) {
    const uint64_t step = r.varint("key");
    if (i > 0 && step == 0) r.fail("keys not strictly increasing");
    if (step >= (uint64_t(1) << 48) || code + step >= (uint64_t(1) << 48)) r.fail("key out of range");
    code += step;
    VoxelChange v;
    v.key = morton::decode(code);
    if (encoding == DeltaEncoding::kClass) {
      const uint8_t cls = r.u8("class");
      if (cls > uint8_t(VoxelClass::kOccupied)) r.fail("invalid class " + std::to_string(cls));
      v.cls = VoxelClass(cls);
    } else {
      const uint32_t bits = getU32(r.take(4, "log-odds"));
      std::memcpy(&v.log_odds, &bits, sizeof(bits));
      if (std::isnan(v.log_odds)) {
        v.cls = VoxelClass::kUnknown;
        v.log_odds = 0.0f;
      } else if (!std::isfinite(v.log_odds)) {
        r.fail("infinite log-odds");
      } else {
        v.cls = v.log_odds >= 0.0f ? VoxelClass::kOccupied : VoxelClass::kFree;
      }
    }
    delta.voxels.push_back(v);
  }
  if (r.remaining() != 0) r.fail(std::to_string(r.remaining()) + " trailing bytes");
  delta.values = encoding;
  return delta;
}

void deleteVoxel(octomap::OcTree& tree, const octomap::OcTreeKey& key) {
  octomap::OcTreeNode* path[kTreeDepth + 1];
  unsigned pos[kTreeDepth];
  octomap::OcTreeNode* node = tree.getRoot();
  if (node == nullptr) return;
  for (unsigned depth = 0; depth < kTreeDepth; ++depth) {
    path[depth] = node;
    pos[depth] = octomap::computeChildIdx(key, int(kTreeDepth - 1 - depth));
    if (!tree.nodeChildExists(node, pos[depth])) {
      if (tree.nodeHasChildren(node)) return;  // already unknown
      tree.expandNode(node);  // pruned: keep the other voxels, drop only this one
    }
    node = tree.getNodeChild(node, pos[depth]);
  }
  // Remove the leaf, then every ancestor left without children; refresh the rest on the way up.
  bool remove_child = true;
  for (int depth = int(kTreeDepth) - 1; depth >= 0; --depth) {
    octomap::OcTreeNode* parent = path[depth];
    if (remove_child) {
      tree.deleteNodeChild(parent, pos[depth]);
      remove_child = !tree.nodeHasChildren(parent);
      if (remove_child) detail::freeEmptyChildArray(parent);
    }
    if (!remove_child) parent->updateOccupancyChildren();
  }
  if (remove_child) tree.clear();  // the root lost its last child
}

namespace {

struct SetValue {
  uint64_t code;  // Morton code of the key
  float value;    // clamped log-odds
};

/// Sets leaf values of a Morton-sorted batch in one depth-first pass (each touched inner node is
/// visited once, pruned nodes expanded, and on the way up pruned again or refreshed).
void setRecurs(octomap::OcTree& tree, octomap::OcTreeNode* node, unsigned depth, bool node_created,
               const SetValue* begin, const SetValue* end) {
  if (depth == kTreeDepth) {
    node->setLogOdds(begin->value);
    return;
  }
  if (!node_created && !tree.nodeHasChildren(node)) tree.expandNode(node);
  const unsigned shift = 3 * (kTreeDepth - 1 - depth);
  for (const SetValue* p = begin; p != end;) {
    const unsigned pos = unsigned(p->code >> shift) & 7u;
    const SetValue* q = p + 1;
    while (q != end && (unsigned(q->code >> shift) & 7u) == pos) ++q;
    bool child_created = false;
    if (!tree.nodeChildExists(node, pos)) {
      tree.createNodeChild(node, pos);
      child_created = true;
    }
    setRecurs(tree, tree.getNodeChild(node, pos), depth + 1, child_created, p, q);
    p = q;
  }
  if (!tree.pruneNode(node)) node->updateOccupancyChildren();
}

}  // namespace

void applyDelta(octomap::OcTree& tree, const MapDelta& delta) {
  if (std::fabs(delta.resolution - tree.getResolution()) > 1e-9 * tree.getResolution()) {
    throw MapCodecError("map delta: resolution " + std::to_string(delta.resolution) + " does not match the tree's " +
                        std::to_string(tree.getResolution()));
  }
  const float lo = tree.getClampingThresMinLog();
  const float hi = tree.getClampingThresMaxLog();
  std::vector<SetValue> sets;
  std::vector<octomap::OcTreeKey> deletes;
  sets.reserve(delta.voxels.size());
  for (const VoxelChange& v : delta.voxels) {
    if (v.cls == VoxelClass::kUnknown) {
      deletes.push_back(v.key);
      continue;
    }
    float value = v.log_odds;
    if (delta.values == DeltaEncoding::kClass) value = v.cls == VoxelClass::kOccupied ? hi : lo;
    if (!std::isfinite(value)) throw MapCodecError("map delta: non-finite log-odds");
    sets.push_back({morton::encode(v.key), std::min(std::max(value, lo), hi)});  // as OcTree::setNodeValue
  }
  if (!std::is_sorted(sets.begin(), sets.end(), [](const SetValue& a, const SetValue& b) { return a.code < b.code; })) {
    std::stable_sort(sets.begin(), sets.end(), [](const SetValue& a, const SetValue& b) { return a.code < b.code; });
  }
  // A key given twice: the last one wins, as with sequential setNodeValue calls.
  size_t out = 0;
  for (size_t i = 0; i < sets.size(); ++i) {
    if (out > 0 && sets[out - 1].code == sets[i].code) {
      sets[out - 1] = sets[i];
    } else {
      sets[out++] = sets[i];
    }
  }
  sets.resize(out);
  if (!sets.empty()) {
    if (tree.getRoot() == nullptr) {
      // OctoMap creates its root only inside its own calls; setting the first value twice is harmless.
      tree.setNodeValue(morton::decode(sets.front().code), sets.front().value, true);
    }
    setRecurs(tree, tree.getRoot(), 0, false, sets.data(), sets.data() + sets.size());
  }
  for (const octomap::OcTreeKey& key : deletes) deleteVoxel(tree, key);
}

std::vector<uint8_t> writeSnapshot(const octomap::OcTree& tree, SnapshotFormat format) {
  std::ostringstream out(std::ios::binary);
  const bool ok = format == SnapshotFormat::kBinary ? tree.writeBinaryConst(out) : tree.write(out);
  if (!ok || !out) throw MapCodecError("snapshot: OctoMap failed to serialise the tree");
  const std::string s = out.str();
  return std::vector<uint8_t>(s.begin(), s.end());
}

std::unique_ptr<octomap::OcTree> readSnapshot(const uint8_t* data, size_t size,
                                              std::optional<SnapshotFormat> expected) {
  if (data == nullptr && size != 0) throw MapCodecError("octree stream: null data");
  const StreamHeader h = parseHeader(data, size);
  if (expected && (*expected == SnapshotFormat::kBinary) != h.binary)
    throw MapCodecError(std::string("octree stream: a ") + (h.binary ? "binary" : "full") + " tree where a " +
                        (h.binary ? "full" : "binary") + " one is expected");
  const uint8_t* body = data + h.body_offset;
  const size_t body_size = size - h.body_offset;
  auto tree = std::make_unique<octomap::OcTree>(h.resolution);
  if (body_size == 0) return tree;  // empty tree: OctoMap writes no nodes at all
  BodyValidator validator(body, body_size);
  if (h.binary) {
    validator.binaryNode(0);
  } else {
    validator.fullNode(0);
  }
  validator.expectEnd();
  std::istringstream in(std::string(reinterpret_cast<const char*>(body), body_size), std::ios::binary);
  if (h.binary) {
    tree->readBinaryData(in);
  } else {
    tree->readData(in);
  }
  if (in.fail()) throw MapCodecError("octree stream: OctoMap failed to read the node stream");
  return tree;
}

uint64_t MapComparison::unionKnown() const {
  uint64_t sum = 0;
  for (const auto& row : counts) {
    for (uint64_t c : row) sum += c;
  }
  return sum - counts[0][0];
}

double MapComparison::agreement() const {
  const uint64_t known = unionKnown();
  return known == 0 ? 1.0 : double(agreeing()) / double(known);
}

MapComparison compareMaps(const octomap::OcTree& a, const octomap::OcTree& b, const std::optional<KeyBox>& box,
                          float log_odds_tolerance) {
  if (std::fabs(a.getResolution() - b.getResolution()) > 1e-9 * a.getResolution()) {
    throw MapCodecError("compare: resolutions differ");
  }
  const KeyBox* clip = box ? &*box : nullptr;
  const std::vector<Interval> ia = leafIntervals(a, clip);
  const std::vector<Interval> ib = leafIntervals(b, clip);
  MapComparison cmp;
  size_t i = 0;
  size_t j = 0;
  uint64_t pos = 0;
  // Sweep both sorted interval lists; gaps are unknown.
  while (i < ia.size() || j < ib.size()) {
    if (i < ia.size() && ia[i].begin + ia[i].length <= pos) {
      ++i;
      continue;
    }
    if (j < ib.size() && ib[j].begin + ib[j].length <= pos) {
      ++j;
      continue;
    }
    const bool in_a = i < ia.size() && ia[i].begin <= pos;
    const bool in_b = j < ib.size() && ib[j].begin <= pos;
    if (!in_a && !in_b) {
      pos = std::min(i < ia.size() ? ia[i].begin : UINT64_MAX, j < ib.size() ? ib[j].begin : UINT64_MAX);
      continue;
    }
    uint64_t seg_end = UINT64_MAX;
    if (i < ia.size()) seg_end = std::min(seg_end, in_a ? ia[i].begin + ia[i].length : ia[i].begin);
    if (j < ib.size()) seg_end = std::min(seg_end, in_b ? ib[j].begin + ib[j].length : ib[j].begin);
    const uint64_t len = seg_end - pos;
    const VoxelClass ca = in_a ? ia[i].cls : VoxelClass::kUnknown;
    const VoxelClass cb = in_b ? ib[j].cls : VoxelClass::kUnknown;
    cmp.counts[int(ca)][int(cb)] += len;
    if (in_a && in_b && std::fabs(ia[i].log_odds - ib[j].log_odds) > log_odds_tolerance) {
      cmp.log_odds_mismatches += len;
    }
    pos = seg_end;
  }
  return cmp;
}

void saveAtomically(const octomap::OcTree& tree, const std::string& path) {
  if (endsWith(path, ".bt")) {
    writeFileAtomically(path, writeSnapshot(tree, SnapshotFormat::kBinary));
    return;
  }
  if (endsWith(path, ".ot")) {
    writeFileAtomically(path, writeSnapshot(tree, SnapshotFormat::kFull));
    return;
  }
  const std::vector<uint8_t> payload = writeSnapshot(tree, SnapshotFormat::kFull);
  std::vector<uint8_t> file;
  file.reserve(kContainerHeader + payload.size());
  file.insert(file.end(), std::begin(kContainerMagic), std::end(kContainerMagic));
  putU64(file, payload.size());
  putU32(file, core::crc32(payload.data(), payload.size()));
  file.insert(file.end(), payload.begin(), payload.end());
  writeFileAtomically(path, file);
}

std::unique_ptr<octomap::OcTree> load(const std::string& path) {
  const std::vector<uint8_t> bytes = readFile(path);
  if (bytes.empty()) throw MapCodecError("load " + path + ": file is empty");
  try {
    if (bytes.size() >= 8 && std::memcmp(bytes.data(), kContainerMagic, 8) == 0) {
      if (bytes.size() < kContainerHeader) throw MapCodecError("container header truncated");
      const uint64_t payload_size = getU64(bytes.data() + 8);
      if (payload_size != bytes.size() - kContainerHeader) {
        throw MapCodecError("container says " + std::to_string(payload_size) + " payload bytes, file has " +
                            std::to_string(bytes.size() - kContainerHeader) + " (truncated or corrupt)");
      }
      const uint8_t* payload = bytes.data() + kContainerHeader;
      if (core::crc32(payload, payload_size) != getU32(bytes.data() + 16)) {
        throw MapCodecError("checksum mismatch (file corrupt)");
      }
      return readSnapshot(payload, payload_size);
    }
    return readSnapshot(bytes.data(), bytes.size());
  } catch (const MapCodecError& e) {
    throw MapCodecError("load " + path + ": " + e.what());
  }
}

void exportBt(const octomap::OcTree& tree, const std::string& path) {
  writeFileAtomically(path, writeSnapshot(tree, SnapshotFormat::kBinary));
}

}  // namespace swap::map
