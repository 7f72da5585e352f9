// HumanPredictionService in process over DDS (loopback UDP, a test-unique domain): the oracle
// echoes the event's ground-truth K̄h, the noisy predictor answers what NoisyPredictor answers
// (and contains k_h at miss rate 0), and a bad truth is reported on Health, not published.
#include "human_prediction_service.h"

#include <cmath>
#include <limits>
#include <memory>

#include <gtest/gtest.h>

#include "human_prediction/wire.h"
#include "services_test_support.h"
#include "triprtd/transport/health_publisher.h"

namespace triprtd::services {
namespace {

namespace dds = testing::dds;
using testing::services::FixtureEvent;
using testing::services::PollThread;
using testing::services::TakeMatching;

class HumanPredictionServiceTest : public testing::services::OneServiceTest {
 protected:
  void Start(std::unique_ptr<online::HumanPredictor> predictor) {
    ASSERT_NO_FATAL_FAILURE(StartHealth("human_prediction", "human_prediction"));
    auto service =
        HumanPredictionService::Create(std::move(predictor), service_side_, health_.get());
    ASSERT_TRUE(service) << service.error().message;
    service_ = std::move(*service);
    service_->SetReady();
    events_.emplace(*transport::Writer<StumbleEvent>::Create(driver_));
    predictions_.emplace(*transport::Reader<HumanPrediction>::Create(driver_));
    ASSERT_TRUE(events_->WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(predictions_->WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(service_->events().WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(service_->predictions().WaitForMatched(1, dds::kTimeout));
    poll_ = std::make_unique<PollThread>([this] { service_->Poll(std::chrono::milliseconds(10)); });
  }
  void TearDown() override { poll_.reset(); }

  std::optional<HumanPrediction> Predict(const StumbleEvent& e,
                                         std::chrono::nanoseconds timeout = dds::kTimeout) {
    EXPECT_TRUE(events_->Write(e));
    return TakeMatching<HumanPrediction>(
        *predictions_, [&](const HumanPrediction& p) { return p.request_id() == e.request_id(); },
        timeout);
  }

  std::unique_ptr<HumanPredictionService> service_;
  std::optional<transport::Writer<StumbleEvent>> events_;
  std::optional<transport::Reader<HumanPrediction>> predictions_;
  std::unique_ptr<PollThread> poll_;
};

TEST_F(HumanPredictionServiceTest, OracleEchoesTheTruth) {
  Start(std::make_unique<online::OraclePredictor>());
  EXPECT_EQ(health_->last().state(), HEALTH_OK);
  for (int ih = 0; ih < 10; ++ih) {
    const StumbleEvent e = FixtureEvent(100 + static_cast<std::uint64_t>(ih), 7, 3, ih);
    const std::optional<HumanPrediction> p = Predict(e);
    ASSERT_TRUE(p) << ih;
    EXPECT_EQ(p->trial_id(), 7u);
    EXPECT_EQ(p->kh_lo(), e.truth_kh_lo());
    EXPECT_EQ(p->kh_hi(), e.truth_kh_hi());
    EXPECT_EQ(p->predictor().to_string(), "oracle");
  }
  poll_.reset();  // the service's thread counts after it writes
  EXPECT_EQ(service_->stats().predictions, 10u);
  EXPECT_EQ(health_->last().errors(), 0u);
}

TEST_F(HumanPredictionServiceTest, NoisyAnswersWhatNoisyPredictorAnswers) {
  constexpr double kWidth = 0.2;
  const online::NoisyPredictor reference(kWidth, 0.0, 42);
  Start(std::make_unique<online::NoisyPredictor>(kWidth, 0.0, 42));
  for (int k = 0; k < 20; ++k) {
    StumbleEvent e = FixtureEvent(200 + static_cast<std::uint64_t>(k), 9, 1, k % 10);
    e.truth_kh(e.truth_kh_lo() + 0.03 * (k % 3));
    const std::optional<HumanPrediction> p = Predict(e);
    ASSERT_TRUE(p) << k;
    const auto want =
        reference.Predict(e.request_id(), e.trial_id(), human_prediction::TruthFromWire(e));
    ASSERT_TRUE(want) << want.error().message;
    EXPECT_EQ(p->kh_lo(), want->kh_lo) << k;
    EXPECT_EQ(p->kh_hi(), want->kh_hi) << k;
    EXPECT_NEAR(p->kh_hi() - p->kh_lo(), kWidth, 1e-12);
    EXPECT_LE(p->kh_lo(), e.truth_kh());
    EXPECT_GE(p->kh_hi(), e.truth_kh());
    EXPECT_EQ(p->predictor().to_string(), "noisy");
  }
}

TEST_F(HumanPredictionServiceTest, ABadTruthIsReportedNotPublished) {
  Start(std::make_unique<online::OraclePredictor>());
  StumbleEvent bad = FixtureEvent(300, 1, 0, 4);
  bad.truth_kh(std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(Predict(bad, std::chrono::milliseconds(300)));
  StumbleEvent outside = FixtureEvent(301, 1, 0, 4);
  outside.truth_kh(0.9);  // not in its own subinterval [0.4, 0.5]
  EXPECT_FALSE(Predict(outside, std::chrono::milliseconds(300)));
  // The service keeps serving.
  ASSERT_TRUE(Predict(FixtureEvent(302, 1, 0, 4)));
  poll_.reset();
  EXPECT_EQ(service_->stats().bad_input, 2u);
  EXPECT_EQ(service_->stats().predictions, 1u);
  EXPECT_EQ(health_->last().errors(), 2u);
  EXPECT_EQ(health_->last().state(), HEALTH_OK);
}

}  // namespace
}  // namespace triprtd::services
