// CheckedTopicDataType: a sample Fast CDR refuses is a false from deserialize, never an
// exception out of the DataReader (found by the topic fuzzers, tests/fuzz/topic_fuzz.cc: a
// KneeTorque whose `saturated` byte was 2, a SensorState with encapsulation kind 0x07).

#include <cstdint>
#include <cstring>
#include <memory>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include "triprtd/transport/topic_type.h"
#include "triprtd/transport/topics.h"

namespace triprtd::transport {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <typename T>
std::unique_ptr<eprosima::fastdds::dds::TopicDataType> Checked() {
  return MakeCheckedType<typename TopicTraits<T>::PubSubType>();
}

KneeTorque Torque() {
  KneeTorque t;
  t.tick(3);
  t.trial_id(1);
  t.torque_nm(-12.5);
  t.saturated(true);
  return t;
}

TEST(TransportCheckedTopicDataTypeTest, DecodesWhatItEncodes) {
  const auto type = Checked<KneeTorque>();
  KneeTorque in = Torque(), out;
  SerializedPayload_t payload(type->getSerializedSizeProvider(&in)());
  ASSERT_TRUE(type->serialize(&in, &payload));
  ASSERT_TRUE(type->deserialize(&payload, &out));
  EXPECT_EQ(out, in);
  EXPECT_EQ(type->getName(), std::string("triprtd::KneeTorque"));
  EXPECT_EQ(type->m_typeSize, KneeTorquePubSubType().m_typeSize);
}

// CDR: tick at 0, trial_id at 8, torque_nm at 16, saturated at 24 (after the 4-byte
// encapsulation header): a boolean byte of 2 is BadParamException in Fast CDR 1.0.
TEST(TransportCheckedTopicDataTypeTest, ABooleanByteOtherThanZeroOrOneIsRefused) {
  const auto type = Checked<KneeTorque>();
  KneeTorque in = Torque(), out;
  SerializedPayload_t payload(type->getSerializedSizeProvider(&in)());
  ASSERT_TRUE(type->serialize(&in, &payload));
  ASSERT_EQ(payload.data[4 + 24], 1);
  payload.data[4 + 24] = 2;
  EXPECT_THROW(KneeTorquePubSubType().deserialize(&payload, &out),
               std::exception);  // why it exists
  bool ok = true;
  EXPECT_NO_THROW(ok = type->deserialize(&payload, &out));
  EXPECT_FALSE(ok);
}

TEST(TransportCheckedTopicDataTypeTest, AnUnknownEncapsulationIsRefused) {
  const auto type = Checked<SensorState>();
  SensorState in, out;
  SerializedPayload_t payload(type->getSerializedSizeProvider(&in)());
  ASSERT_TRUE(type->serialize(&in, &payload));
  payload.data[1] = 0x07;  // XCDR2 kind: not what Fast CDR 1.0 reads as DDS_CDR
  bool ok = true;
  EXPECT_NO_THROW(ok = type->deserialize(&payload, &out));
  EXPECT_FALSE(ok);
}

TEST(TransportCheckedTopicDataTypeTest, ATruncatedSampleIsRefused) {
  const auto type = Checked<PlanResult>();
  PlanResult in, out;
  in.detail("why");
  SerializedPayload_t payload(type->getSerializedSizeProvider(&in)());
  ASSERT_TRUE(type->serialize(&in, &payload));
  for (std::uint32_t n = 0; n < payload.length; ++n) {
    SerializedPayload_t cut(payload.length);
    std::memcpy(cut.data, payload.data, n);
    cut.length = n;
    bool ok = true;
    EXPECT_NO_THROW(ok = type->deserialize(&cut, &out)) << n;
    EXPECT_FALSE(ok) << n << " of " << payload.length << " bytes";
  }
}

}  // namespace
}  // namespace triprtd::transport
