#pragma once
// UDP over plain POSIX sockets: non-blocking, IPv4, unicast and multicast. Receives into a
// caller's bounded buffer and reports datagrams that did not fit (MSG_TRUNC) instead of
// reading them partially.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sslrl::net {

struct Endpoint {
  std::uint32_t address = 0;   // IPv4, host byte order
  std::uint16_t port = 0;
  bool is_multicast() const { return (address >> 28) == 0xE; }
  std::string to_string() const;
  friend bool operator==(const Endpoint&, const Endpoint&) = default;
};

// "A.B.C.D:PORT", "localhost:PORT" or "A.B.C.D" (with `default_port`); nullopt if malformed.
std::optional<Endpoint> parse_endpoint(std::string_view text, std::optional<std::uint16_t> default_port = {});
std::optional<std::uint32_t> parse_ipv4(std::string_view text);

inline constexpr std::uint32_t kLoopback = 0x7F000001;  // 127.0.0.1

// Seconds on the monotonic clock: for the timeouts and rates of the network loops.
inline double steady_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Datagram {
  std::size_t size = 0;        // bytes in the buffer
  std::size_t wire_size = 0;   // bytes the datagram had; > buffer size: truncated
  Endpoint from;
  bool truncated() const { return wire_size > size; }
};

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket();
  UdpSocket(UdpSocket&& o) noexcept;
  UdpSocket& operator=(UdpSocket&& o) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  // A socket bound to `local` (port 0: any free port). Throws std::system_error.
  static UdpSocket bind(Endpoint local, bool reuse = false);
  // Joins multicast group `group` on the interface with address `iface` (0: the default) and
  // receives on group.port; several receivers may share the port.
  static UdpSocket multicast_receiver(Endpoint group, std::uint32_t iface);
  // A sender; multicast goes out on `iface` (0: the default), looped back to this host. With
  // `bind_address` (e.g. kLoopback) the socket is bound to it on any free port, so nothing it
  // sends leaves that interface; 0 leaves it unbound (the system picks at the first send).
  static UdpSocket sender(std::uint32_t multicast_iface = 0, int multicast_ttl = 1, std::uint32_t bind_address = 0);

  bool send_to(const Endpoint& to, std::span<const char> bytes) const;
  // Non-blocking: nullopt when nothing is waiting.
  std::optional<Datagram> receive(std::span<char> buffer) const;

  int fd() const { return fd_; }
  std::uint16_t local_port() const;
  std::uint32_t local_address() const;  // host byte order; 0: unbound or any
  bool valid() const { return fd_ >= 0; }

 private:
  explicit UdpSocket(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// Waits until one of the sockets is readable or `timeout_s` passes; returns the readable mask
// (bit i for sockets[i]). EINTR returns 0.
std::uint32_t wait_readable(std::span<const UdpSocket* const> sockets, double timeout_s);

}  // namespace sslrl::net
