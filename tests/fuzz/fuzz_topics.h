#pragma once
/// The TopicDataType that transport::Reader<T> registers for topic type T (fastddsgen's
/// PubSubType inside transport::CheckedTopicDataType), so the topic fuzzers decode bytes exactly
/// as a service's DataReader does.

#include <memory>

#include "triprtd/transport/topic_type.h"
#include "triprtd/transport/topics.h"

namespace triprtd::fuzz {

template <typename T>
std::unique_ptr<eprosima::fastdds::dds::TopicDataType> ReaderType() {
  return transport::MakeCheckedType<typename transport::TopicTraits<T>::PubSubType>();
}

}  // namespace triprtd::fuzz
