#include "web/frame_hub.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

namespace sslrl::web {
namespace {

using namespace std::chrono_literals;

TEST(FrameHub, PublishNeverWaitsForAStalledClient) {
  FrameHub hub(/*queue_capacity=*/8, /*max_clients=*/4);
  const auto stalled = hub.subscribe();
  const auto reader = hub.subscribe();
  ASSERT_TRUE(stalled && reader);
  // 10000 frames with a client that never reads: each publish returns, the stalled queue
  // stays at its capacity and drops its oldest frames.
  for (int i = 0; i < 10000; ++i) hub.publish(std::to_string(i));
  EXPECT_EQ(hub.published(), 10000u);
  EXPECT_EQ(stalled->queued(), 8u);
  EXPECT_EQ(stalled->received(), 10000u);
  EXPECT_EQ(stalled->dropped(), 10000u - 8u);
  EXPECT_EQ(hub.dropped(), 2 * (10000u - 8u));
  // What a client gets after a stall is the newest frames, in order.
  for (int i = 10000 - 8; i < 10000; ++i) {
    const auto m = reader->pop(0ms);
    ASSERT_TRUE(m);
    EXPECT_EQ(*m, std::to_string(i));
  }
  EXPECT_FALSE(reader->pop(0ms));
}

TEST(FrameHub, ANewClientStartsWithTheLastFrame) {
  FrameHub hub;
  hub.publish("a");
  hub.publish("b");
  const auto c = hub.subscribe();
  const auto m = c->pop(0ms);
  ASSERT_TRUE(m);
  EXPECT_EQ(*m, "b");
  EXPECT_FALSE(c->pop(0ms));
}

TEST(FrameHub, SubscribeIsRefusedBeyondMaxClients) {
  FrameHub hub(4, 2);
  const auto a = hub.subscribe();
  const auto b = hub.subscribe();
  EXPECT_TRUE(a && b);
  EXPECT_FALSE(hub.subscribe());
  hub.unsubscribe(a);
  EXPECT_EQ(hub.clients(), 1u);
  EXPECT_TRUE(hub.subscribe());
}

TEST(FrameHub, CloseWakesAWaitingClientAndRefusesNewOnes) {
  FrameHub hub;
  const auto c = hub.subscribe();
  std::thread closer([&] {
    std::this_thread::sleep_for(20ms);
    hub.close();
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(c->pop(60s));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 30s) << "pop returned on close, not on timeout";
  closer.join();
  EXPECT_TRUE(c->closed());
  EXPECT_FALSE(hub.subscribe());
}

TEST(FrameHub, AWaitingClientWakesOnPublish) {
  FrameHub hub;
  const auto c = hub.subscribe();
  std::thread publisher([&] {
    std::this_thread::sleep_for(20ms);
    hub.publish("x");
  });
  const auto m = c->pop(60s);
  publisher.join();
  ASSERT_TRUE(m);
  EXPECT_EQ(*m, "x");
}

}  // namespace
}  // namespace sslrl::web
