#include "net/ssl_log.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace sslrl::net {
namespace {

std::string temp_path(const char* name) {
  return (std::filesystem::path(::testing::TempDir()) / (std::string("sslrl_net_") + name)).string();
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<LogRecord> sample_records() {
  std::string binary;
  for (int i = 0; i < 256; ++i) binary.push_back(static_cast<char>(i));
  return {{1700000000000000000, 4, "vision bytes"}, {1700000000016666667, 3, binary}, {1700000000033333333, 4, ""}};
}

TEST(SslLog, WrittenLogReadsBackIdentically) {
  const std::string path = temp_path("roundtrip.log");
  {
    LogWriter w(path);
    for (const LogRecord& r : sample_records()) w.write(r);
    EXPECT_EQ(w.records(), 3);
  }
  const LogContents c = read_log(path);
  EXPECT_EQ(c.version, 1);
  EXPECT_FALSE(c.truncated);
  EXPECT_EQ(c.records, sample_records());
  std::filesystem::remove(path);
}

TEST(SslLog, HeaderAndRecordsAreBigEndianAsTheFormatSays) {
  const std::string path = temp_path("layout.log");
  {
    LogWriter w(path);
    w.write({0x0102030405060708, 4, "ab"});
  }
  const std::string b = file_bytes(path);
  const std::string expected = std::string("SSL_LOG_FILE") + std::string("\0\0\0\1", 4) +
                               std::string("\1\2\3\4\5\6\7\x08", 8) + std::string("\0\0\0\4", 4) +
                               std::string("\0\0\0\2", 4) + "ab";
  EXPECT_EQ(b, expected);
  std::filesystem::remove(path);
}

TEST(SslLog, ALogCutOffMidRecordKeepsTheCompleteRecords) {
  const std::string path = temp_path("cut.log");
  {
    LogWriter w(path);
    for (const LogRecord& r : sample_records()) w.write(r);
  }
  std::string b = file_bytes(path);
  b.resize(b.size() - 1);  // the last record is empty: this cuts its header
  const auto c = parse_log(b);
  ASSERT_TRUE(c);
  EXPECT_TRUE(c->truncated);
  EXPECT_EQ(c->records.size(), 2u);
  std::filesystem::remove(path);
}

TEST(SslLog, AFileWithoutTheHeaderIsRefusedWithItsName) {
  const std::string path = temp_path("bad.log");
  std::ofstream(path) << "not a log";
  try {
    (void)read_log(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  std::filesystem::remove(path);
}

TEST(SslLog, ARecordClaimingAHugeSizeEndsTheLog) {
  std::string b = std::string("SSL_LOG_FILE") + std::string("\0\0\0\1", 4) + std::string(8, '\0') +
                  std::string("\0\0\0\4", 4) + std::string("\x7f\xff\xff\xff", 4) + "x";
  const auto c = parse_log(b);
  ASSERT_TRUE(c);
  EXPECT_TRUE(c->truncated);
  EXPECT_TRUE(c->records.empty());
}

}  // namespace
}  // namespace sslrl::net
