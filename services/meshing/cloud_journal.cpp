#include "meshing/cloud_journal.hpp"

#include "core/crc32.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace swap::meshing {

namespace {

constexpr uint32_t kRecordMagic = 0x53574A31;  // "SWJ1"
constexpr size_t kSyncEvery = 20;

// Record: magic, semantic id, point count, payload crc, then count x (point xyz, view dir xyz).
std::vector<uint8_t> encode(uint32_t id, const OrientedCloud& cloud) {
  const uint32_t count = static_cast<uint32_t>(cloud.points.size());
  std::vector<uint8_t> payload(size_t(count) * 6 * sizeof(float));
  auto* f = reinterpret_cast<float*>(payload.data());
  for (uint32_t i = 0; i < count; ++i) {
    const Eigen::Vector3f d = i < cloud.view_dirs.size() ? cloud.view_dirs[i] : Eigen::Vector3f::Zero();
    std::memcpy(f + 6 * i, cloud.points[i].data(), 3 * sizeof(float));
    std::memcpy(f + 6 * i + 3, d.data(), 3 * sizeof(float));
  }
  const uint32_t header[4] = {kRecordMagic, id, count, core::crc32(payload.data(), payload.size())};
  std::vector<uint8_t> out(sizeof(header) + payload.size());
  std::memcpy(out.data(), header, sizeof(header));
  std::memcpy(out.data() + sizeof(header), payload.data(), payload.size());
  return out;
}

// Reads records from a stream; returns the byte offset after the last intact one.
size_t readRecords(std::istream& in, const std::function<void(uint32_t, const OrientedCloud&)>& restore,
                   size_t& points) {
  size_t good = 0;
  in.seekg(0, std::ios::end);
  const auto size = static_cast<size_t>(std::max<std::streamoff>(0, in.tellg()));
  in.seekg(0, std::ios::beg);
  for (;;) {
    uint32_t header[4];
    if (!in.read(reinterpret_cast<char*>(header), sizeof(header))) break;
    if (header[0] != kRecordMagic || header[2] > (1u << 26)) break;
    // A record cannot be longer than what is left of the file: a corrupt count (a 16-byte file
    // claiming 2^26 points) ends the replay instead of allocating for it.
    const size_t payload_size = size_t(header[2]) * 6 * sizeof(float);
    if (payload_size > size - static_cast<size_t>(in.tellg())) break;
    std::vector<uint8_t> payload(payload_size);
    if (!in.read(reinterpret_cast<char*>(payload.data()), static_cast<std::streamsize>(payload.size()))) break;
    if (core::crc32(payload.data(), payload.size()) != header[3]) break;
    OrientedCloud cloud;
    const auto* f = reinterpret_cast<const float*>(payload.data());
    for (uint32_t i = 0; i < header[2]; ++i) {
      cloud.points.emplace_back(f[6 * i], f[6 * i + 1], f[6 * i + 2]);
      cloud.view_dirs.emplace_back(f[6 * i + 3], f[6 * i + 4], f[6 * i + 5]);
    }
    restore(header[1], cloud);
    points += cloud.points.size();
    good = static_cast<size_t>(in.tellg());
  }
  return good;
}

}  // namespace

CloudJournal::CloudJournal(std::filesystem::path dir) : dir_(std::move(dir)) {
  std::filesystem::create_directories(dir_);
}

CloudJournal::~CloudJournal() {
  if (journal_) {
    std::fflush(journal_);
    fsync(fileno(journal_));
    std::fclose(journal_);
  }
}

void CloudJournal::openJournal(bool truncate) {
  if (journal_) std::fclose(journal_);
  const auto path = dir_ / "clouds.journal";
  journal_ = std::fopen(path.c_str(), truncate ? "wb" : "ab");
  if (!journal_) throw std::runtime_error("cannot open " + path.string());
  journal_bytes_ = truncate ? 0 : std::filesystem::file_size(path);
}

size_t CloudJournal::replay(const std::function<void(uint32_t, const OrientedCloud&)>& restore) {
  size_t points = 0;
  if (std::ifstream in(dir_ / "clouds.checkpoint", std::ios::binary); in) readRecords(in, restore, points);
  const auto journal = dir_ / "clouds.journal";
  if (std::filesystem::exists(journal)) {
    size_t good = 0;
    {
      std::ifstream in(journal, std::ios::binary);
      good = readRecords(in, restore, points);
    }
    if (good < std::filesystem::file_size(journal)) std::filesystem::resize_file(journal, good);
  }
  openJournal(false);
  return points;
}

void CloudJournal::append(uint32_t semantic_id, const OrientedCloud& batch) {
  if (!journal_) openJournal(false);
  const auto bytes = encode(semantic_id, batch);
  if (std::fwrite(bytes.data(), 1, bytes.size(), journal_) != bytes.size() || std::fflush(journal_) != 0) {
    // A full disk leaves part of the record in the file: cut it off, or every record appended
    // after space returns would sit behind it, where the replay (which stops at the first bad
    // record) never reaches. The next append reopens the file.
    const std::string err = std::strerror(errno);
    std::fclose(journal_);
    journal_ = nullptr;
    const auto path = dir_ / "clouds.journal";
    if (::truncate(path.c_str(), static_cast<off_t>(journal_bytes_)) != 0)
      throw std::runtime_error("cannot append to " + path.string() + ": " + err + "; cannot cut the torn record: " +
                               std::strerror(errno));
    throw std::runtime_error("cannot append to " + path.string() + ": " + err);
  }
  journal_bytes_ += bytes.size();
  if (++unsynced_ >= kSyncEvery) {
    fsync(fileno(journal_));
    unsynced_ = 0;
  }
}

void CloudJournal::checkpoint(const std::map<uint32_t, OrientedCloud>& clouds) {
  const auto tmp = dir_ / "clouds.checkpoint.tmp";
  // Every write is checked: on a full disk (or any I/O error) the temporary file is removed, the
  // previous checkpoint and the journal stay as they were, and the caller is told.
  std::FILE* out = std::fopen(tmp.c_str(), "wb");
  if (!out) throw std::runtime_error("cannot write " + tmp.string() + ": " + std::strerror(errno));
  bool ok = true;
  for (const auto& [id, cloud] : clouds) {
    const auto bytes = encode(id, cloud);
    ok = ok && std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size();
  }
  ok = ok && std::fflush(out) == 0 && fsync(fileno(out)) == 0;
  const int error = ok ? 0 : errno;
  ok = std::fclose(out) == 0 && ok;
  if (!ok) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error("cannot write the cloud checkpoint " + tmp.string() + ": " +
                             std::strerror(error ? error : errno) + " (the previous checkpoint is kept)");
  }
  std::filesystem::rename(tmp, dir_ / "clouds.checkpoint");
  if (const int dir = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY); dir >= 0) {
    fsync(dir);  // the rename itself survives a power loss
    ::close(dir);
  }
  openJournal(true);  // everything in the journal is now in the checkpoint
}

}  // namespace swap::meshing
