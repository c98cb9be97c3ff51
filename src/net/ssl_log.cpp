#include "net/ssl_log.hpp"

#include <cstring>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace sslrl::net {

namespace {

constexpr char kMagic[] = "SSL_LOG_FILE";
constexpr std::size_t kMagicSize = 12;
constexpr std::int32_t kVersion = 1;

template <class T>
void put_be(std::string& out, T v) {
  using U = std::make_unsigned_t<T>;
  const U u = static_cast<U>(v);
  for (int i = static_cast<int>(sizeof(T)) - 1; i >= 0; --i) {
    out.push_back(static_cast<char>((u >> (8 * i)) & 0xFF));
  }
}

template <class T>
T get_be(std::string_view b, std::size_t at) {
  using U = std::make_unsigned_t<T>;
  U u = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) u = static_cast<U>((u << 8) | static_cast<unsigned char>(b[at + i]));
  return static_cast<T>(u);
}

}  // namespace

LogWriter::LogWriter(const std::string& path) : out_(path, std::ios::binary | std::ios::trunc), path_(path) {
  if (!out_) throw std::runtime_error(fmt::format("cannot write log file {}", path));
  std::string header(kMagic, kMagicSize);
  put_be<std::int32_t>(header, kVersion);
  out_.write(header.data(), static_cast<std::streamsize>(header.size()));
}

void LogWriter::write(const LogRecord& r) {
  std::string head;
  put_be<std::int64_t>(head, r.timestamp_ns);
  put_be<std::int32_t>(head, r.type);
  put_be<std::int32_t>(head, static_cast<std::int32_t>(r.message.size()));
  out_.write(head.data(), static_cast<std::streamsize>(head.size()));
  out_.write(r.message.data(), static_cast<std::streamsize>(r.message.size()));
  if (!out_) throw std::runtime_error(fmt::format("cannot write log file {}", path_));
  ++records_;
}

void LogWriter::flush() { out_.flush(); }

std::optional<LogContents> parse_log(std::string_view b) {
  if (b.size() < kMagicSize + 4 || std::memcmp(b.data(), kMagic, kMagicSize) != 0) return std::nullopt;
  LogContents c;
  c.version = get_be<std::int32_t>(b, kMagicSize);
  std::size_t at = kMagicSize + 4;
  while (at < b.size()) {
    if (b.size() - at < 16) {
      c.truncated = true;
      break;
    }
    LogRecord r;
    r.timestamp_ns = get_be<std::int64_t>(b, at);
    r.type = get_be<std::int32_t>(b, at + 8);
    const std::int32_t size = get_be<std::int32_t>(b, at + 12);
    at += 16;
    if (size < 0 || size > kMaxLogMessageBytes || static_cast<std::size_t>(size) > b.size() - at) {
      c.truncated = true;
      break;
    }
    r.message.assign(b.data() + at, static_cast<std::size_t>(size));
    at += static_cast<std::size_t>(size);
    c.records.push_back(std::move(r));
  }
  return c;
}

LogContents read_log(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read log file {}", path));
  std::ostringstream s;
  s << in.rdbuf();
  const std::string bytes = s.str();
  auto c = parse_log(bytes);
  if (!c) throw std::runtime_error(fmt::format("{}: not an SSL log file (no SSL_LOG_FILE header)", path));
  if (c->version != kVersion) {
    throw std::runtime_error(fmt::format("{}: SSL log version {} is not supported (only 1)", path, c->version));
  }
  return std::move(*c);
}

}  // namespace sslrl::net
