// Loopback only: 127.0.0.1 and multicast on the loopback interface, free ports.
#include "net/udp.hpp"

#include <gtest/gtest.h>

#include <string>

namespace sslrl::net {
namespace {

TEST(Endpoint, ParsesAddressesAndRefusesMalformedOnes) {
  EXPECT_EQ(parse_endpoint("224.5.23.2:10020"), (Endpoint{0xE0051702, 10020}));
  EXPECT_EQ(parse_endpoint("localhost:5"), (Endpoint{kLoopback, 5}));
  EXPECT_EQ(parse_endpoint("127.0.0.1", 10300), (Endpoint{kLoopback, 10300}));
  EXPECT_TRUE(parse_endpoint("224.5.23.2:10020")->is_multicast());
  EXPECT_FALSE(parse_endpoint("127.0.0.1:1")->is_multicast());
  for (const char* bad : {"", ":1", "1.2.3:4", "1.2.3.4.5:6", "256.0.0.1:1", "1.2.3.4:", "1.2.3.4:65536", "a.b.c.d:1",
                          "1.2.3.4:12x", "1.2.3.4"}) {
    EXPECT_FALSE(parse_endpoint(bad)) << bad;
  }
  EXPECT_EQ(parse_endpoint("10.0.0.1:80")->to_string(), "10.0.0.1:80");
}

TEST(UdpSocket, UnicastDatagramArrivesWithItsSender) {
  UdpSocket rx = UdpSocket::bind({kLoopback, 0});
  UdpSocket tx = UdpSocket::bind({kLoopback, 0});
  ASSERT_NE(rx.local_port(), 0);
  const std::string msg = "hello";
  ASSERT_TRUE(tx.send_to({kLoopback, rx.local_port()}, msg));
  const UdpSocket* s[] = {&rx};
  ASSERT_EQ(wait_readable(s, 2.0), 1u);
  char buf[64];
  const auto d = rx.receive(buf);
  ASSERT_TRUE(d);
  EXPECT_EQ(std::string(buf, d->size), msg);
  EXPECT_EQ(d->from.port, tx.local_port());
  EXPECT_FALSE(rx.receive(buf));  // non-blocking: nothing more
}

TEST(UdpSocket, OversizedDatagramIsReportedTruncated) {
  UdpSocket rx = UdpSocket::bind({kLoopback, 0});
  UdpSocket tx = UdpSocket::sender();
  const std::string big(5000, 'x');
  ASSERT_TRUE(tx.send_to({kLoopback, rx.local_port()}, big));
  const UdpSocket* s[] = {&rx};
  ASSERT_EQ(wait_readable(s, 2.0), 1u);
  char buf[100];
  const auto d = rx.receive(buf);
  ASSERT_TRUE(d);
  EXPECT_TRUE(d->truncated());
  EXPECT_EQ(d->wire_size, 5000u);
  EXPECT_EQ(d->size, 100u);
}

TEST(UdpSocket, MulticastOnLoopbackReachesAGroupMember) {
  // A free port for the group: bind port 0 on loopback to get one.
  std::uint16_t port = UdpSocket::bind({kLoopback, 0}).local_port();
  const Endpoint group{0xE0051702, port};  // 224.5.23.2
  UdpSocket rx;
  try {
    rx = UdpSocket::multicast_receiver(group, kLoopback);
  } catch (const std::system_error& e) {
    GTEST_SKIP() << "no multicast on loopback here: " << e.what();
  }
  UdpSocket tx = UdpSocket::sender(kLoopback);
  const UdpSocket* s[] = {&rx};
  char buf[64];
  std::optional<Datagram> d;
  for (int attempt = 0; attempt < 5 && !d; ++attempt) {
    ASSERT_TRUE(tx.send_to(group, std::string("vision")));
    if (wait_readable(s, 0.5)) d = rx.receive(buf);
  }
  ASSERT_TRUE(d);
  EXPECT_EQ(std::string(buf, d->size), "vision");
}

}  // namespace
}  // namespace sslrl::net
