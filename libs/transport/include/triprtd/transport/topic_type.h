#pragma once
/// The TopicDataType every Reader<T>/Writer<T> (and the raw endpoints' key computation) uses:
/// fastddsgen's PubSubType with decoding that never throws. fastddsgen 2.3.0's deserialize
/// catches only Fast CDR's NotEnoughMemoryException; a sample with an unknown encapsulation kind
/// or a boolean byte other than 0 or 1 raises BadParamException, which Fast DDS 2.9 does not
/// catch either, so one malformed sample off the wire escaped DataReader::take_next_sample into
/// the service and stopped it. Here any Fast CDR exception makes deserialize (and getKey) return
/// false: Fast DDS then drops the sample ("Error deserializing sample") and the reader goes on.

#include <cstdint>
#include <functional>
#include <memory>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace triprtd::transport {

class CheckedTopicDataType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  /// Takes the generated type's name, size and key flag.
  explicit CheckedTopicDataType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> typed);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  /// False (never an exception) for bytes Fast CDR refuses.
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override;
  bool is_bounded() const override;
  bool is_plain() const override;
  bool construct_sample(void* memory) const override;

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> typed_;
};

/// CheckedTopicDataType over `PubSubType` (fastddsgen's type for one topic).
template <typename PubSubType>
std::unique_ptr<eprosima::fastdds::dds::TopicDataType> MakeCheckedType() {
  return std::make_unique<CheckedTopicDataType>(std::make_unique<PubSubType>());
}

}  // namespace triprtd::transport
