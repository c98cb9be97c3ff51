#pragma once
// SSL log files, the league's format (ssl-logtools, ssl-go-tools): the 12 bytes "SSL_LOG_FILE",
// a big-endian int32 version (1), then records of big-endian int64 receive time (ns since the
// unix epoch), int32 message type, int32 size, and `size` bytes of the message.

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace sslrl::net {

enum class LogMessageType : std::int32_t {
  blank = 0,
  unknown = 1,
  vision_2010 = 2,
  referee_2013 = 3,
  vision_2014 = 4,   // SSL_WrapperPacket
  tracker_2020 = 5,
  index_2021 = 6,
};

struct LogRecord {
  std::int64_t timestamp_ns = 0;
  std::int32_t type = 0;
  std::string message;
  friend bool operator==(const LogRecord&, const LogRecord&) = default;
};

// Largest message a reader accepts; a record claiming more is treated as damage.
inline constexpr std::int32_t kMaxLogMessageBytes = 16 * 1024 * 1024;

class LogWriter {
 public:
  // Creates or truncates `path` and writes the header; throws std::runtime_error.
  explicit LogWriter(const std::string& path);
  void write(const LogRecord& r);
  void flush();
  std::int64_t records() const { return records_; }

 private:
  std::ofstream out_;
  std::string path_;
  std::int64_t records_ = 0;
};

// Reads a whole log. Throws std::runtime_error naming the file and the offset on a missing or
// wrong header; a truncated last record (a log cut off mid-write) ends the log, and
// `truncated` says so.
struct LogContents {
  std::int32_t version = 0;
  std::vector<LogRecord> records;
  bool truncated = false;
};
LogContents read_log(const std::string& path);
// The same from bytes in memory (nullopt for a bad header), for the fuzzer and tests.
std::optional<LogContents> parse_log(std::string_view bytes);

}  // namespace sslrl::net
