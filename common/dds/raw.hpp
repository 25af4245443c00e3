#pragma once
// A pass-through type support: samples are the serialized bytes themselves (the 4-byte
// encapsulation and the CDR that follows), under any type name. Readers of it see exactly what
// came off the wire (recorders); writers of it put any bytes on the wire under a real type's name
// (the hostile peer of the tests, replay of recordings). It matches the real type's endpoints
// because DDS matches by type name (and keyedness), not by layout.

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <array>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dds/participant.hpp"

namespace swap::dds {

struct RawSample {
  std::vector<uint8_t> bytes;  ///< encapsulation + CDR, as on the wire
  /// The instance of a keyed topic the bytes belong to (writers; readers get it from Fast DDS).
  std::array<uint8_t, 16> key{};
};

class RawTypeSupport : public eprosima::fastdds::dds::TopicDataType {
 public:
  using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;
  using type = RawSample;

  RawTypeSupport(const std::string& type_name, bool keyed) {
    setName(type_name.c_str());
    m_typeSize = 64 * 1024;  // an initial payload size: the pools grow to any sample
    m_isGetKeyDefined = keyed;
  }

  bool serialize(void* data, Payload* payload) override {
    const auto& bytes = static_cast<RawSample*>(data)->bytes;
    if (bytes.size() > payload->max_size) return false;  // the pool sizes it by getSerializedSizeProvider
    if (!bytes.empty()) std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<uint32_t>(bytes.size());
    // Fast DDS reads the byte order of its own header from here; the bytes say what they say.
    payload->encapsulation = bytes.size() >= 2 && bytes[1] == 0 ? CDR_BE : CDR_LE;
    return true;
  }
  bool deserialize(Payload* payload, void* data) override {
    auto& bytes = static_cast<RawSample*>(data)->bytes;
    bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool) override {
    if (!m_isGetKeyDefined) return false;
    std::memcpy(handle->value, static_cast<RawSample*>(data)->key.data(), 16);
    return true;
  }
};

/// What a raw endpoint needs of the real type: its name and whether it is keyed.
struct RawType {
  std::string name;
  bool keyed = false;
};
template <class PubSubType>
RawType rawTypeOf() {
  PubSubType real;
  return {real.getName(), real.m_isGetKeyDefined};
}

/// Writes raw samples on a topic under the real type's name, with the topic's writer QoS.
class RawWriter {
 public:
  template <class PubSubType>
  RawWriter(Participant& participant, const Topic<PubSubType>& topic)
      : RawWriter(participant, topic.name, topic.qos, rawTypeOf<PubSubType>()) {}
  RawWriter(Participant& participant, std::string_view name, std::string_view qos, const RawType& type)
      : participant_(participant) {
    auto& t = participant.rawTopic(name, new RawTypeSupport(type.name, type.keyed));
    writer_ = participant.publisher().create_datawriter_with_profile(&t, std::string(qos) + "_writer");
    if (!writer_) throw std::runtime_error("cannot create a raw DDS writer for '" + std::string(name) + "'");
  }
  ~RawWriter() { participant_.publisher().delete_datawriter(writer_); }
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;

  bool write(RawSample& sample) { return writer_->write(&sample); }
  int matchedReaders() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  eprosima::fastdds::dds::DataWriter& raw() { return *writer_; }

 private:
  Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

/// Receives the bytes of every sample on a topic, as they came, with the topic's reader QoS.
class RawReader : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(const RawSample&, const eprosima::fastdds::dds::SampleInfo&)>;
  template <class PubSubType>
  RawReader(Participant& participant, const Topic<PubSubType>& topic, Callback on_sample)
      : RawReader(participant, topic.name, topic.qos, rawTypeOf<PubSubType>(), std::move(on_sample)) {}
  RawReader(Participant& participant, std::string_view name, std::string_view qos, const RawType& type,
            Callback on_sample)
      : participant_(participant), on_sample_(std::move(on_sample)) {
    auto& t = participant.rawTopic(name, new RawTypeSupport(type.name, type.keyed));
    reader_ = participant.subscriber().create_datareader_with_profile(
        &t, std::string(qos) + "_reader", this, eprosima::fastdds::dds::StatusMask::data_available());
    if (!reader_) throw std::runtime_error("cannot create a raw DDS reader for '" + std::string(name) + "'");
  }
  ~RawReader() override {
    reader_->set_listener(nullptr);
    participant_.subscriber().delete_datareader(reader_);
  }
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;
  int matchedWriters() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    RawSample sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      if (info.valid_data) on_sample_(sample, info);
  }
  Participant& participant_;
  Callback on_sample_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace swap::dds
