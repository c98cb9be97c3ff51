#include "web/server.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "rl/model_file.hpp"

namespace sslrl::web {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

ViewerExperiment exp1() {
  ViewerExperiment x;
  x.name = "exp1";
  x.test_seed = 2015;
  x.mlp.inputs = tasks::ShootTask::kNumBaseFeatures;
  x.mlp.hidden = {6};
  x.mlp.outputs = 1;
  return x;
}

class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // The process id keeps two checkouts testing at once on one machine apart.
    path_ = fs::path(::testing::TempDir()) /
            (std::string("sslrl_web_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  void write(const std::string& name, const std::string& text) const {
    fs::create_directories((path_ / name).parent_path());
    std::ofstream(path_ / name, std::ios::binary) << text;
  }

 private:
  fs::path path_;
};

// A server on a free port of 127.0.0.1, serving until the fixture ends.
class ServerTest : public ::testing::Test {
 protected:
  void start(ServerOptions options = {}) {
    ::signal(SIGPIPE, SIG_IGN);  // as sslrl serve does: a vanished client is a failed write
    options.port = 0;
    server_ = std::make_unique<ViewerServer>(std::move(options), live_, hub_);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->listen(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(5, 0);
    for (int i = 0; i < 200 && !client_->Get("/api/live/status"); ++i) std::this_thread::sleep_for(10ms);
  }
  void TearDown() override {
    if (server_) server_->stop();
    if (thread_.joinable()) thread_.join();
  }
  // A request exactly as written, target untouched (httplib's client would encode it).
  std::string raw_request(const std::string& request) const {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port_));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    EXPECT_EQ(::send(fd, request.data(), request.size(), 0), static_cast<ssize_t>(request.size()));
    std::string reply;
    char buf[4096];
    timeval tv{5, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) reply.append(buf, static_cast<std::size_t>(n));
    ::close(fd);
    return reply;
  }
  int status_of(const std::string& target) const {
    const std::string reply = raw_request("GET " + target + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    return reply.size() > 12 ? std::stoi(reply.substr(9, 3)) : -1;
  }

  FrameHub hub_{120, 8};
  LiveSession live_{{exp1()}, {}, hub_};
  std::unique_ptr<ViewerServer> server_;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
  int port_ = 0;
};

TEST_F(ServerTest, ServesItsOwnPage) {
  start();
  auto r = client_->Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_NE(r->body.find("<canvas id=\"live-canvas\""), std::string::npos);
  r = client_->Get("/viewer.js");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  r = client_->Get("/api/catalog");
  ASSERT_TRUE(r);
  EXPECT_EQ(json::parse(r->body)["experiments"][0]["name"], "exp1");
}

TEST_F(ServerTest, UnknownPathsAre404) {
  start();
  EXPECT_EQ(status_of("/nothing.js"), 404);
  EXPECT_EQ(status_of("/api/nothing"), 404);
  EXPECT_EQ(status_of("/etc/passwd"), 404);
  // Run and record endpoints exist only when a directory was given.
  EXPECT_EQ(status_of("/api/run/metrics"), 404);
  EXPECT_EQ(status_of("/api/records"), 404);
}

TEST_F(ServerTest, DotDotPathsAreRefused) {
  ScratchDir dir;
  dir.write("records/index.json", "{}");
  dir.write("secret.json", "{\"secret\": 1}");
  ServerOptions o;
  o.records = dir.path() / "records";
  start(o);
  EXPECT_EQ(status_of("/../secret.json"), 400);
  EXPECT_EQ(status_of("/api/records/../secret.json"), 400);
  EXPECT_EQ(status_of("/api/records/..%2Fsecret.json"), 400);
  EXPECT_EQ(status_of("/api/records/%2e%2e%2fsecret.json"), 400);
  EXPECT_EQ(status_of("/api/records/%2E%2E/secret.json"), 400);
  EXPECT_EQ(status_of("/api/records/index.json"), 200);
}

TEST_F(ServerTest, RecordsServeOnlyPlainJsonNamesFromTheirDirectory) {
  ScratchDir dir;
  dir.write("records/index.json", R"({"episodes": []})");
  dir.write("records/episode_0000.json", R"({"frames": []})");
  dir.write("records/notes.txt", "private");
  ServerOptions o;
  o.records = dir.path() / "records";
  start(o);
  auto r = client_->Get("/api/records/episode_0000.json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->body, R"({"frames": []})");
  EXPECT_EQ(status_of("/api/records/notes.txt"), 400);
  EXPECT_EQ(status_of("/api/records/.hidden.json"), 400);
  EXPECT_EQ(status_of("/api/records/missing.json"), 404);
  r = client_->Get("/api/records");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_TRUE(is_safe_record_name("episode_0001.json"));
  EXPECT_FALSE(is_safe_record_name("a/b.json"));
  EXPECT_FALSE(is_safe_record_name("..json"));
  EXPECT_FALSE(is_safe_record_name(std::string(200, 'a') + ".json"));
}

TEST_F(ServerTest, OversizedBodyIsRejected) {
  start();
  const std::string big(5000, ' ');
  auto r = client_->Post("/api/live/control", big, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_TRUE(live_.status()["playing"].get<bool>());
}

TEST_F(ServerTest, ControlsAnswerWithTheStatusOrSayWhatIsWrong) {
  start();
  auto r = client_->Post("/api/live/control", R"({"action": "pause"})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_FALSE(json::parse(r->body)["playing"].get<bool>());
  r = client_->Post("/api/live/control", "{not json", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  r = client_->Post("/api/live/control", R"({"action": "fly"})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_NE(json::parse(r->body)["error"].get<std::string>().find("fly"), std::string::npos);
  r = client_->Post("/api/live/place", R"({"what": "ball", "x": 99, "y": 0})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
}

TEST_F(ServerTest, AStalledClientDoesNotStallTheSimulator) {
  start();
  // A client that asks for the stream and never reads a byte.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  const int small = 4096;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port_));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  const std::string request = "GET /api/live/stream HTTP/1.1\r\nHost: x\r\n\r\n";
  ASSERT_EQ(::send(fd, request.data(), request.size(), 0), static_cast<ssize_t>(request.size()));
  for (int i = 0; i < 500 && hub_.clients() == 0; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(hub_.clients(), 1u);
  // Far more frames than the socket buffers and the client's queue hold, produced as fast
  // as the session can: every tick must come back and publish its frame.
  constexpr int kTicks = 40000;
  const std::uint64_t before = hub_.published();
  for (int i = 0; i < kTicks; ++i) live_.tick();
  EXPECT_GT(hub_.dropped(), 0u) << "the stalled client's queue overflowed and dropped frames";
  // The same ticks of a session nobody watches publish exactly as many frames: the stalled
  // client held nothing up.
  FrameHub alone_hub;
  LiveSession alone({exp1()}, {}, alone_hub);
  for (int i = 0; i < kTicks; ++i) alone.tick();
  EXPECT_EQ(hub_.published() - before, alone_hub.published());
  EXPECT_EQ(live_.frames_simulated(), alone.frames_simulated());
  // A second client still gets live frames while the first one stalls.
  std::string got;
  httplib::Client reader("127.0.0.1", port_);
  reader.set_read_timeout(5, 0);
  std::thread ticker([&] {
    for (int i = 0; i < 200; ++i) {
      live_.tick();
      std::this_thread::sleep_for(2ms);
    }
  });
  reader.Get("/api/live/stream", [&](const char* data, std::size_t n) {
    got.append(data, n);
    return got.find("\"s\"") == std::string::npos || std::count(got.begin(), got.end(), '\n') < 10;
  });
  ticker.join();
  EXPECT_GE(std::count(got.begin(), got.end(), '\n'), 10) << got;
  ::close(fd);
}

TEST_F(ServerTest, AVanishedClientIsDroppedAndTheServerGoesOn) {
  start();
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port_));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  const std::string request = "GET /api/live/stream HTTP/1.1\r\nHost: x\r\n\r\n";
  ASSERT_EQ(::send(fd, request.data(), request.size(), 0), static_cast<ssize_t>(request.size()));
  for (int i = 0; i < 500 && hub_.clients() == 0; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(hub_.clients(), 1u);
  ::close(fd);
  // The next writes to it fail; its stream ends and it leaves the hub.
  for (int i = 0; i < 500 && hub_.clients() != 0; ++i) {
    live_.tick();
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(hub_.clients(), 0u);
  auto r = client_->Get("/api/live/status");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST_F(ServerTest, DashboardFollowsTheRunDirectory) {
  ScratchDir dir;
  const ViewerExperiment x = exp1();
  dir.write("run/metrics.csv", "episodes,success_rate\n100,0.5\n200,0.75\n300,0.");
  ServerOptions o;
  o.run = RunSource{dir.path() / "run", x};
  start(o);
  auto r = client_->Get("/api/run/metrics");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(json::parse(r->body)["rows"], json({{100, 0.5}, {200, 0.75}})) << "the unfinished row is left out";
  EXPECT_EQ(status_of("/api/run/value_map"), 404) << "no model yet";
  EXPECT_EQ(status_of("/api/run/eval"), 404);
  // A model appears (training wrote its first checkpoint): the map is computed from it.
  rl::ModelInfo info;
  info.episodes = 200;
  rl::save_model(dir.path() / "run/model.sslrl", rl::Mlp(x.mlp, 3), info);
  r = client_->Get("/api/run/value_map?vary=ball&x=0.5&y=0&heading=0&nx=10&ny=8");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json vm = json::parse(r->body);
  EXPECT_EQ(vm["values"].size(), 80u);
  EXPECT_EQ(vm["episodes"], 200);
  EXPECT_LT(vm["min"].get<double>(), vm["max"].get<double>());
  EXPECT_EQ(status_of("/api/run/value_map?nx=1000"), 400);
  EXPECT_EQ(status_of("/api/run/value_map?x=abc"), 400);
  EXPECT_EQ(status_of("/api/run/value_map?x=50"), 400);
  EXPECT_EQ(status_of("/api/run/value_map?vary=robot"), 400);
  dir.write("run/eval.json", R"({"learned": {"successes": 3}})");
  r = client_->Get("/api/run/eval");
  ASSERT_TRUE(r);
  EXPECT_EQ(json::parse(r->body)["learned"]["successes"], 3);
}

TEST(MetricsCsv, ParsesRowsOfNumbersAndSkipsBrokenOnes) {
  const json j = metrics_csv_to_json("a,b\r\n1,2\r\nx,3\n4\n5,6\n7,");
  EXPECT_EQ(j["columns"], json({"a", "b"}));
  EXPECT_EQ(j["rows"], json({{1, 2}, {5, 6}}));
}

}  // namespace
}  // namespace sslrl::web
