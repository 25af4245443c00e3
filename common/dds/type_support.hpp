#pragma once
// The type support every swap topic is registered with (Participant::topic): the fastddsgen one,
// made safe to receive. fastddsgen's deserialize lets fastcdr's BadParamException (a boolean
// byte of 2, a wrong encapsulation) out into Fast DDS's take, which ends the process; its getKey
// throws on a key longer than its buffer, on the receive thread. Here no exception leaves either.
//
// A payload is decoded only when it is at most maxWireBytes<T>() and the generated wire check
// (swap_msgs/wire_check.hpp) finds its bytes well-formed; otherwise it is not decoded at all. A
// refused sample is still handed to the Reader, marked, so that the Reader can count it with
// its sender (SampleInfo), which the type support never sees.

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastrtps/utils/md5.h>

#include <cstring>
#include <exception>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "dds/validation.hpp"
#include "swap_msgs/wire_check.hpp"

namespace swap::dds {

/// A sample as the Reader takes it: the message, or why its bytes were refused.
template <class Message>
struct Received : Message {
  std::string refused;  ///< "" when the payload decoded
};

template <class PubSubType>
class SafeTypeSupport : public PubSubType {
 public:
  using Message = typename PubSubType::type;
  using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;

  // Every sample this type support creates is a Received<Message>: Fast DDS's own (the key
  // holder of a keyed topic's history) and the Reader's.
  void* createData() override { return static_cast<Message*>(new Received<Message>()); }
  void deleteData(void* data) override { delete static_cast<Received<Message>*>(static_cast<Message*>(data)); }

  /// Always true: a refused payload is delivered as a Received with `refused` set.
  bool deserialize(Payload* payload, void* data) override {
    auto& out = static_cast<Received<Message>&>(*static_cast<Message*>(data));
    out.refused = refusal(*payload);
    if (!out.refused.empty()) return true;
    try {
      if (!PubSubType::deserialize(payload, data)) out.refused = "payload ends before the message does";
    } catch (const eprosima::fastcdr::exception::Exception& e) {
      out.refused = std::string("undecodable: ") + e.what();
    } catch (const std::bad_alloc&) {
      out.refused = "undecodable: out of memory";
    } catch (const std::exception& e) {
      out.refused = std::string("undecodable: ") + e.what();
    }
    return true;
  }

  bool serialize(void* data, Payload* payload) override {
    try {
      return PubSubType::serialize(data, payload);
    } catch (const std::exception&) {
      return false;
    }
  }

  /// Never fails for a keyed type: Fast DDS 2.9.1 keeps a complete sample whose key it could not
  /// compute in its history without an instance and then asserts (DataReaderHistory.cpp:822).
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    try {
      return PubSubType::getKey(data, handle, force_md5);
    } catch (const std::exception&) {
      // A key longer than the generated buffer (a 5000-byte service name): its MD5, as the
      // generated code does for keys over 16 bytes, from a buffer the size of the message.
      if (!this->m_isGetKeyDefined) return false;
      const auto& message = *static_cast<const Message*>(data);
      std::vector<char> buffer(Message::getCdrSerializedSize(message) + 16);
      eprosima::fastcdr::FastBuffer fast(buffer.data(), buffer.size());
      eprosima::fastcdr::Cdr ser(fast, eprosima::fastcdr::Cdr::BIG_ENDIANNESS);
      try {
        message.serializeKey(ser);
      } catch (const std::exception&) {
        return false;
      }
      ::MD5 md5;  // Fast DDS's, at global scope as the generated code uses it
      md5.init();
      md5.update(buffer.data(), static_cast<unsigned int>(ser.getSerializedDataLength()));
      md5.finalize();
      std::memcpy(handle->value, md5.digest, 16);
      return true;
    }
  }

  /// Why a payload must not be decoded ("" when it may).
  std::string refusal(const Payload& payload) const {
    const uint32_t max = maxWireBytes<Message>();
    if (payload.length > max)
      return std::to_string(payload.length) + " bytes, more than the " + std::to_string(max) + " a " +
             this->getName() + " can take";
    return msgs::wireError<Message>(payload.data, payload.length);
  }
};

/// Serialized bytes from outside DDS (a recording) decoded with the checks every Reader applies;
/// nothing (and the reason in `why`) if they are refused.
template <class PubSubType>
std::optional<typename PubSubType::type> decodeChecked(const std::vector<uint8_t>& bytes, std::string* why = nullptr) {
  using Message = typename PubSubType::type;
  thread_local SafeTypeSupport<PubSubType> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  Received<Message> message;
  type.deserialize(&payload, static_cast<Message*>(&message));
  std::string refused = message.refused.empty() ? invalid(static_cast<const Message&>(message)) : message.refused;
  if (!refused.empty()) {
    if (why) *why = std::move(refused);
    return std::nullopt;
  }
  return std::optional<Message>(std::move(static_cast<Message&>(message)));
}

}  // namespace swap::dds
