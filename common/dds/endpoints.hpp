#pragma once
// Typed DDS writer and reader over a Participant, with QoS from the named XML profiles.

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/log.hpp"
#include "dds/participant.hpp"
#include "dds/rejections.hpp"
#include "dds/type_support.hpp"
#include "dds/validation.hpp"

namespace swap::dds {

using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

/// Under DDS-Security a refused endpoint means the identity's permissions do not grant the topic.
inline std::string permissionHint() {
  return " (DDS-Security: the permissions of this identity do not allow it; see config/security/access.yaml)";
}

/// Polls `count()` until it reaches `n` or the timeout passes.
template <class CountFn>
bool waitForCount(CountFn count, int n, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (count() < n) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

/// Publishes messages of one IDL type on one topic.
template <class PubSubType>
class Writer {
 public:
  using Message = typename PubSubType::type;

  Writer(Participant& participant, const Topic<PubSubType>& spec) : participant_(participant) {
    const auto profile = std::string(spec.qos) + "_writer";
    writer_ = participant.publisher().create_datawriter_with_profile(&participant.topic(spec), profile);
    if (!writer_)
      throw std::runtime_error("cannot create DDS writer for '" + std::string(spec.name) + "' with profile '" +
                               profile + "'" + (participant.secure() ? permissionHint() : ""));
  }
  ~Writer() { participant_.publisher().delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Sends one sample; false if it could not be queued (e.g. history full past max_blocking_time).
  bool write(const Message& message) { return writer_->write(const_cast<Message*>(&message)); }

  int matchedReaders() const { return matchedStatus().current_count; }
  /// Readers ever matched: it grows with every match, also when one replaces another in between.
  int readersEverMatched() const { return matchedStatus().total_count; }
  bool waitForReaders(int n, std::chrono::milliseconds timeout) const {
    return waitForCount([this] { return matchedReaders(); }, n, timeout);
  }
  /// Blocks until every matched reliable reader acknowledged all samples (or the timeout).
  bool waitForAcknowledgments(std::chrono::milliseconds timeout) {
    const eprosima::fastrtps::Duration_t t(static_cast<double>(timeout.count()) / 1000.0);
    return writer_->wait_for_acknowledgments(t) == ReturnCode::RETCODE_OK;
  }
  fdds::DataWriter& raw() { return *writer_; }

 private:
  fdds::PublicationMatchedStatus matchedStatus() const {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status;
  }

  Participant& participant_;
  fdds::DataWriter* writer_ = nullptr;
};

/// Receives messages of one IDL type. With a callback, every valid sample is handed to it on the
/// middleware's listener thread (keep it short, hand work to your own thread); without, call take().
/// A sample that does not pass validation.hpp never reaches the callback or take(): it is
/// counted per topic and sender (rejections.hpp) and dropped.
template <class PubSubType>
class Reader : private fdds::DataReaderListener {
 public:
  using Message = typename PubSubType::type;
  using Callback = std::function<void(const Message&, const fdds::SampleInfo&)>;
  /// alive / not-alive writer counts after a liveliness change, and the writer concerned.
  using LivelinessCallback = std::function<void(const fdds::LivelinessChangedStatus&)>;
  /// A writer matched (current_count_change +1) or unmatched (-1): last_publication_handle.
  using MatchCallback = std::function<void(const fdds::SubscriptionMatchedStatus&)>;

  Reader(Participant& participant, const Topic<PubSubType>& spec, Callback on_message = {},
         LivelinessCallback on_liveliness = {}, MatchCallback on_match = {})
      : participant_(participant),
        topic_(spec.name),
        on_message_(std::move(on_message)),
        on_liveliness_(std::move(on_liveliness)),
        on_match_(std::move(on_match)) {
    const auto profile = std::string(spec.qos) + "_reader";
    const bool listen = on_message_ || on_liveliness_ || on_match_;
    fdds::StatusMask mask = fdds::StatusMask::none();
    if (on_message_) mask |= fdds::StatusMask::data_available();
    if (on_liveliness_) mask |= fdds::StatusMask::liveliness_changed();
    if (on_match_) mask |= fdds::StatusMask::subscription_matched();
    // The listener may run before create_datareader returns (a writer already matched, its
    // latched samples): callbacks use the DataReader they are given, never reader_.
    reader_ = participant.subscriber().create_datareader_with_profile(
        &participant.topic(spec), profile, listen ? this : nullptr, mask);
    if (!reader_)
      throw std::runtime_error("cannot create DDS reader for '" + topic_ + "' with profile '" + profile + "'" +
                               (participant.secure() ? permissionHint() : ""));
  }
  ~Reader() override {
    reader_.load()->set_listener(nullptr);
    participant_.subscriber().delete_datareader(reader_.load());
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Takes up to `max_samples` valid samples waiting (for readers without a callback); the rest
  /// stay in the reader's history, which the QoS bounds.
  std::vector<Message> take(size_t max_samples = SIZE_MAX) {
    std::vector<Message> out;
    Received<Message> sample;
    fdds::SampleInfo info;
    while (out.size() < max_samples && takeNext(reader_, sample, info))
      if (accepted(sample, info)) out.push_back(sample);
    return out;
  }


  /// Blocks until a sample is waiting (true) or the timeout passes (false).
  bool waitForSample(std::chrono::milliseconds timeout) {
    return reader_.load()->wait_for_unread_message(
        eprosima::fastrtps::Duration_t(static_cast<double>(timeout.count()) / 1e3));
  }

  /// Writers matched; 0 while the reader is still being created (a callback of its own may ask).
  int matchedWriters() const {
    fdds::DataReader* reader = reader_.load();
    if (!reader) return 0;
    fdds::SubscriptionMatchedStatus status;
    reader->get_subscription_matched_status(status);
    return status.current_count;
  }
  bool waitForWriters(int n, std::chrono::milliseconds timeout) const {
    return waitForCount([this] { return matchedWriters(); }, n, timeout);
  }
  fdds::DataReader& raw() { return *reader_.load(); }
  /// Samples this reader refused (validation.hpp).
  uint64_t refused() const { return refused_.load(); }

 private:
  bool takeNext(fdds::DataReader* reader, Received<Message>& sample, fdds::SampleInfo& info) {
    // The type support (type_support.hpp) decodes into the Received it is given.
    return reader->take_next_sample(static_cast<Message*>(&sample), &info) == ReturnCode::RETCODE_OK;
  }
  bool accepted(const Received<Message>& sample, const fdds::SampleInfo& info) {
    if (!info.valid_data) return false;
    std::string why = sample.refused;
    if (why.empty()) why = invalid(static_cast<const Message&>(sample));
    if (why.empty()) return true;
    ++refused_;
    participant_.reject(topic_, participant_.senderIdentity(info), why);
    return false;
  }
  void on_data_available(fdds::DataReader* reader) override {
    Received<Message> sample;
    fdds::SampleInfo info;
    while (takeNext(reader, sample, info)) {
      if (!accepted(sample, info)) continue;
      // A handler that throws on one bad sample must not take the process (or the listener) down.
      try {
        on_message_(sample, info);
      } catch (const std::exception& e) {
        spdlog::error("{}: message handler failed: {}", topic_, e.what());
      }
    }
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) override {
    if (on_liveliness_) on_liveliness_(status);
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    if (on_match_) on_match_(status);
  }

  Participant& participant_;
  std::string topic_;
  Callback on_message_;
  LivelinessCallback on_liveliness_;
  MatchCallback on_match_;
  std::atomic<uint64_t> refused_{0};
  std::atomic<fdds::DataReader*> reader_{nullptr};  // set once created; the listener may run before
};

template <class PubSubType>
Writer(Participant&, const Topic<PubSubType>&) -> Writer<PubSubType>;
template <class PubSubType>
Reader(Participant&, const Topic<PubSubType>&) -> Reader<PubSubType>;

}  // namespace swap::dds
