// The arbiter's round protocol (libs/online/round_joiner.h) on plain inputs and an injected
// clock: joins in either order, repeats, malformed inputs, the trial-id check, expiry,
// eviction when max_pending rounds wait, and the order rounds start in. No DDS, no sleeps.
#include "triprtd/online/round_joiner.h"

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace triprtd::online {
namespace {

struct Event {
  std::uint64_t id = 0;
  std::uint32_t trial = 0;
  std::int32_t step = 0;
  std::uint64_t request_id() const { return id; }
  std::uint32_t trial_id() const { return trial; }
  std::int32_t step_length_index() const { return step; }
};

struct Prediction {
  std::uint64_t id = 0;
  std::uint32_t trial = 0;
  double lo = 0.2, hi = 0.3;
  std::uint64_t request_id() const { return id; }
  std::uint32_t trial_id() const { return trial; }
  double kh_lo() const { return lo; }
  double kh_hi() const { return hi; }
};

using Joiner = RoundJoiner<Event, Prediction>;

Joiner Make(double timeout_s = 3.0, std::size_t max_pending = 64) {
  return Joiner({timeout_s, max_pending, 1024});
}

TEST(RoundJoinerTest, JoinsEitherOrderAndStartsTheOldestFirst) {
  Joiner j = Make();
  std::vector<JoinNotice> n;
  EXPECT_EQ(j.OfferPrediction({2, 20}, "", 0.0, &n).taken,
            JoinOffer::kHeld);  // round 2's prediction first
  EXPECT_EQ(j.OfferEvent({1, 10, 3}, "", 0.1, &n).taken, JoinOffer::kHeld);
  EXPECT_TRUE(j.NeedsPrediction());
  EXPECT_FALSE(j.NextRound()) << "neither round is complete";
  j.OfferPrediction({1, 10}, "", 0.2, &n);
  j.OfferEvent({2, 20, 4}, "", 0.3, &n);
  EXPECT_TRUE(n.empty());
  const auto first = j.NextRound();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->event.id, 2u) << "round 2 was seen first (its prediction at t = 0)";
  const auto second = j.NextRound();
  ASSERT_TRUE(second);
  EXPECT_EQ(second->event.id, 1u);
  EXPECT_EQ(second->event.step, 3);
  EXPECT_FALSE(j.NextRound());
  EXPECT_EQ(j.pending(), 0u);
}

TEST(RoundJoinerTest, RepeatsOfHeldOrStartedInputsAreIgnored) {
  Joiner j = Make();
  std::vector<JoinNotice> n;
  j.OfferEvent({5, 1}, "", 0.0, &n);
  EXPECT_EQ(j.OfferEvent({5, 1}, "", 0.1, &n).taken, JoinOffer::kRepeat) << "held already";
  j.OfferPrediction({5, 1}, "", 0.2, &n);
  ASSERT_TRUE(j.NextRound());
  EXPECT_EQ(j.OfferEvent({5, 1}, "", 0.3, &n).taken, JoinOffer::kRepeat) << "started already";
  EXPECT_EQ(j.OfferPrediction({5, 1}, "", 0.3, &n).taken, JoinOffer::kRepeat);
  EXPECT_EQ(j.stats().repeats, 3u);
  EXPECT_TRUE(n.empty());
  EXPECT_EQ(j.pending(), 0u) << "a repeat opens no round";
}

TEST(RoundJoinerTest, AMalformedEventIsAnsweredWithTheHeldPredictionsMidKh) {
  Joiner j = Make();
  std::vector<JoinNotice> n;
  j.OfferPrediction({7, 3, 0.4, 0.6}, "", 0.0, &n);
  const JoinOffer o = j.OfferEvent({7, 3, 2}, "q0_rad[1]: not finite", 0.1, &n);
  EXPECT_EQ(o.taken, JoinOffer::kMalformed);
  EXPECT_EQ(o.malformation, "q0_rad[1]: not finite");
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0].kind, JoinNotice::kFallback);
  EXPECT_EQ(n[0].request_id, 7u);
  EXPECT_EQ(n[0].step_length_index, 2);
  EXPECT_DOUBLE_EQ(n[0].kh_model, 0.5);
  EXPECT_EQ(n[0].reason, "bad StumbleEvent: q0_rad[1]: not finite");
  EXPECT_EQ(j.pending(), 0u);
  EXPECT_TRUE(j.Answered(7));
  EXPECT_EQ(j.OfferEvent({7, 3, 2}, "", 0.2, &n).taken, JoinOffer::kRepeat)
      << "answered: a good copy starts nothing";
}

TEST(RoundJoinerTest, APredictionForAnotherTrialIsMalformedAndItsEventFallsBack) {
  Joiner j = Make();
  std::vector<JoinNotice> n;
  j.OfferEvent({9, 4, 1}, "", 0.0, &n);
  const JoinOffer o = j.OfferPrediction({9, 5}, "", 0.1, &n);
  EXPECT_EQ(o.taken, JoinOffer::kMalformed);
  EXPECT_EQ(o.malformation, "trial_id: 5, the StumbleEvent's is 4");
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0].trial_id, 4u) << "the event's trial is the one waiting";
  EXPECT_EQ(n[0].step_length_index, 1);
  EXPECT_FALSE(j.NextRound());
}

TEST(RoundJoinerTest, UnjoinedInputsExpireAfterTheTimeoutOnTheInjectedClock) {
  Joiner j = Make(3.0);
  std::vector<JoinNotice> n;
  j.OfferEvent({1, 1, 0}, "", 10.0, &n);
  j.OfferPrediction({2, 2}, "", 11.0, &n);
  j.Expire(13.0, &n);
  EXPECT_TRUE(n.empty()) << "3 s have not passed for either";
  j.Expire(13.5, &n);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0].kind, JoinNotice::kFallback);
  EXPECT_EQ(n[0].request_id, 1u);
  EXPECT_EQ(n[0].reason, "no HumanPrediction within 3 s");
  n.clear();
  j.Expire(14.5, &n);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0].kind, JoinNotice::kUnjoinedPrediction);
  EXPECT_EQ(n[0].request_id, 2u);
  EXPECT_EQ(j.stats().expired, 2u);
  EXPECT_EQ(j.pending(), 0u);
  // A lone prediction is not remembered: its event, should it still come, waits on its own.
  EXPECT_FALSE(j.Answered(2));
  n.clear();
  EXPECT_EQ(j.OfferEvent({2, 2, 0}, "", 15.0, &n).taken, JoinOffer::kHeld);
  EXPECT_TRUE(j.Answered(1)) << "the expired event was answered";
}

TEST(RoundJoinerTest, AnEventWithoutItsPredictionFallsBackAtTheDeadlineNotThePendingTimeout) {
  Joiner j({/*pending_timeout_s=*/3.0, 64, 1024, /*event_deadline_s=*/0.075});
  std::vector<JoinNotice> n;
  j.OfferEvent({1, 10, 3}, "", 1.0, &n);
  ASSERT_TRUE(j.NextEventDeadline());
  EXPECT_DOUBLE_EQ(*j.NextEventDeadline(), 1.075);
  j.Expire(1.07, &n);
  EXPECT_TRUE(n.empty()) << "before its deadline";
  j.Expire(1.075, &n);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0].kind, JoinNotice::kFallback);
  EXPECT_EQ(n[0].request_id, 1u);
  EXPECT_EQ(n[0].trial_id, 10u);
  EXPECT_EQ(n[0].step_length_index, 3);
  EXPECT_EQ(n[0].reason,
            "no HumanPrediction by the planning deadline (75 ms after the StumbleEvent)");
  EXPECT_FALSE(j.NextEventDeadline());
  EXPECT_EQ(j.OfferPrediction({1, 10}, "", 1.2, &n).taken, JoinOffer::kRepeat)
      << "the round was answered";
  n.clear();
  // A lone prediction is no stumble to answer: only the pending timeout cleans it up.
  j.OfferPrediction({2, 20}, "", 1.0, &n);
  EXPECT_FALSE(j.NextEventDeadline());
  j.Expire(2.0, &n);
  EXPECT_TRUE(n.empty());
  j.Expire(4.01, &n);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0].kind, JoinNotice::kUnjoinedPrediction);
}

TEST(RoundJoinerTest, TheDeadlineRunsFromTheEventsArrivalAndTheJoinedRoundCarriesIt) {
  Joiner j({3.0, 64, 1024, 0.075});
  std::vector<JoinNotice> n;
  j.OfferPrediction({5, 50}, "", 3.0, &n);  // the prediction first: no deadline yet
  j.OfferEvent({5, 50, 1}, "", 3.5, &n);
  j.Expire(3.56, &n);
  EXPECT_TRUE(n.empty()) << "joined before its deadline";
  const auto joined = j.NextRound();
  ASSERT_TRUE(joined);
  EXPECT_DOUBLE_EQ(joined->event_seen_s, 3.5);
  j.OfferEvent({6, 60, 1}, "", 4.0, &n);
  j.OfferPrediction({6, 60}, "", 4.07, &n);  // in time: 70 ms after its event
  j.Expire(4.2, &n);
  EXPECT_TRUE(n.empty()) << "a complete round is not answered by the joiner";
  const auto second = j.NextRound();
  ASSERT_TRUE(second);
  EXPECT_DOUBLE_EQ(second->event_seen_s, 4.0);
}

TEST(RoundJoinerTest, TheOldestUnjoinedRoundIsEvictedWhenMaxPendingWait) {
  Joiner j = Make(3.0, 2);
  std::vector<JoinNotice> n;
  j.OfferEvent({1, 1}, "", 0.0, &n);
  j.OfferPrediction({2, 2}, "", 0.1, &n);
  EXPECT_TRUE(n.empty());
  j.OfferEvent({3, 3}, "", 0.2, &n);  // a third round: round 1 (the oldest) goes
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0].kind, JoinNotice::kFallback);
  EXPECT_EQ(n[0].request_id, 1u);
  EXPECT_EQ(n[0].reason, "no HumanPrediction before 2 later rounds were waiting");
  EXPECT_EQ(j.pending(), 2u);
  n.clear();
  j.OfferEvent({4, 4}, "", 0.3, &n);  // now round 2, a lone prediction, goes: reported only
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0].kind, JoinNotice::kUnjoinedPrediction);
  EXPECT_EQ(n[0].request_id, 2u);
  EXPECT_EQ(j.stats().expired, 2u);
  n.clear();
  j.OfferPrediction({3, 3}, "", 0.4, &n);  // completing a held round adds none
  EXPECT_TRUE(n.empty());
  const auto next = j.NextRound();
  ASSERT_TRUE(next);
  EXPECT_EQ(next->event.id, 3u);
}

TEST(RoundJoinerTest, AnsweredIdsAreRememberedUpToTheirBound) {
  Joiner j({3.0, 64, 2});
  std::vector<JoinNotice> n;
  j.MarkAnswered(1);
  j.MarkAnswered(2);
  j.MarkAnswered(3);  // 1 is forgotten
  EXPECT_FALSE(j.Answered(1));
  EXPECT_TRUE(j.Answered(3));
  j.MarkAnswered(0);  // id 0 names no round
  EXPECT_FALSE(j.Answered(0));
  EXPECT_EQ(j.OfferEvent({1, 1}, "", 0.0, &n).taken, JoinOffer::kHeld);
}

}  // namespace
}  // namespace triprtd::online
