#include "triprtd/transport/topic_type.h"

#include <utility>

#include <fastcdr/exceptions/Exception.h>

namespace triprtd::transport {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

CheckedTopicDataType::CheckedTopicDataType(std::unique_ptr<dds::TopicDataType> typed)
    : typed_(std::move(typed)) {
  setName(typed_->getName());
  m_typeSize = typed_->m_typeSize;
  m_isGetKeyDefined = typed_->m_isGetKeyDefined;
}

bool CheckedTopicDataType::serialize(void* data, SerializedPayload_t* payload) {
  try {
    return typed_->serialize(data, payload);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
}

bool CheckedTopicDataType::deserialize(SerializedPayload_t* payload, void* data) {
  try {
    return typed_->deserialize(payload, data);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
}

std::function<std::uint32_t()> CheckedTopicDataType::getSerializedSizeProvider(void* data) {
  return typed_->getSerializedSizeProvider(data);
}

void* CheckedTopicDataType::createData() { return typed_->createData(); }
void CheckedTopicDataType::deleteData(void* data) { typed_->deleteData(data); }

bool CheckedTopicDataType::getKey(void* data, InstanceHandle_t* handle, bool force_md5) {
  try {
    return typed_->getKey(data, handle, force_md5);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
}

bool CheckedTopicDataType::is_bounded() const { return typed_->is_bounded(); }
bool CheckedTopicDataType::is_plain() const { return typed_->is_plain(); }
bool CheckedTopicDataType::construct_sample(void* memory) const {
  return typed_->construct_sample(memory);
}

}  // namespace triprtd::transport
