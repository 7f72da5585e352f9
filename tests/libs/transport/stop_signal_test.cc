#include "triprtd/transport/stop_signal.h"

#include <csignal>
#include <thread>

#include <gtest/gtest.h>

namespace triprtd::transport {
namespace {

using namespace std::chrono_literals;

TEST(TransportStopSignalTest, SigtermRequestsTheStop) {
  auto stop = StopSignal::Install();
  ASSERT_TRUE(stop) << stop.error().message;
  EXPECT_FALSE((*stop)->stop_requested());
  EXPECT_FALSE((*stop)->WaitFor(10ms));
  std::raise(SIGTERM);
  EXPECT_TRUE((*stop)->WaitFor(5s));
  EXPECT_TRUE((*stop)->stop_requested());
  EXPECT_EQ((*stop)->signal_number(), SIGTERM);
}

TEST(TransportStopSignalTest, SigintFromAnotherThreadWakesTheWaiter) {
  auto stop = StopSignal::Install();
  ASSERT_TRUE(stop);
  std::thread sender([] {
    std::this_thread::sleep_for(20ms);
    kill(getpid(), SIGINT);
  });
  (*stop)->Wait();
  sender.join();
  EXPECT_EQ((*stop)->signal_number(), SIGINT);
}

TEST(TransportStopSignalTest, RestoresThePreviousHandlers) {
  struct sigaction before {};
  sigaction(SIGTERM, nullptr, &before);
  { ASSERT_TRUE(StopSignal::Install()); }
  struct sigaction after {};
  sigaction(SIGTERM, nullptr, &after);
  EXPECT_EQ(after.sa_handler, before.sa_handler);
}

TEST(TransportStopSignalTest, OnlyOnePerProcess) {
  auto first = StopSignal::Install();
  ASSERT_TRUE(first);
  auto second = StopSignal::Install();
  ASSERT_FALSE(second);
  EXPECT_NE(second.error().message.find("already"), std::string::npos);
  first->reset();
  EXPECT_TRUE(StopSignal::Install());
}

TEST(TransportStopSignalTest, RequestStopFromCode) {
  auto stop = StopSignal::Install();
  ASSERT_TRUE(stop);
  std::thread requester([&] {
    std::this_thread::sleep_for(10ms);
    (*stop)->RequestStop();
  });
  EXPECT_TRUE((*stop)->WaitFor(5s));
  requester.join();
  EXPECT_EQ((*stop)->signal_number(), 0);
}

}  // namespace
}  // namespace triprtd::transport
