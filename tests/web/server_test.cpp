#include "web/server.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "rl/model_file.hpp"

namespace sslrl::web {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

ViewerExperiment server_exp1() {
  ViewerExperiment x;
  x.name = "exp1";
  x.test_seed = 2015;
  rl::MlpShape v;
  v.inputs = tasks::ShootTask::kNumBaseFeatures;
  v.hidden = {6};
  v.outputs = 1;
  x.mlp_shapes = {v};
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
  // What a browser on this page sends as Host.
  std::string host() const { return "127.0.0.1:" + std::to_string(port_); }
  // A connected socket to the server (the caller closes it).
  int connect_raw() const {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port_));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    return fd;
  }
  // Everything the server sends on `fd` until it closes it or `wait` passes.
  static std::string read_until_closed(int fd, std::chrono::milliseconds wait) {
    timeval tv{static_cast<time_t>(wait.count() / 1000), static_cast<suseconds_t>((wait.count() % 1000) * 1000)};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    std::string reply;
    char buf[4096];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) reply.append(buf, static_cast<std::size_t>(n));
    return reply;
  }
  static int status_in(const std::string& reply) { return reply.size() > 12 ? std::stoi(reply.substr(9, 3)) : -1; }
  int status_of(const std::string& target) const {
    const std::string reply = raw_request("GET " + target + " HTTP/1.1\r\nHost: " + host() + "\r\nConnection: close\r\n\r\n");
    return reply.size() > 12 ? std::stoi(reply.substr(9, 3)) : -1;
  }

  FrameHub hub_{120, 8};
  LiveSession live_{{server_exp1()}, {}, hub_};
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
  const std::string request = "GET /api/live/stream HTTP/1.1\r\nHost: " + host() + "\r\n\r\n";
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
  LiveSession alone({server_exp1()}, {}, alone_hub);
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
  const std::string request = "GET /api/live/stream HTTP/1.1\r\nHost: " + host() + "\r\n\r\n";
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
  const ViewerExperiment x = server_exp1();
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
  rl::save_model(dir.path() / "run/model.sslrl", rl::Mlp(x.mlp_shapes.front(), 3), info);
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

TEST_F(ServerTest, AHundredSlowClientsDoNotDelayANormalRequest) {
  start();
  // 100 clients that each send their request one byte every 0.26 s: before, they held all 80
  // worker threads and a normal request waited 29 s.
  const std::string request = "GET /api/live/status HTTP/1.1\r\nHost: " + host() + "\r\nX-Pad: " +
                              std::string(40, 'p') + "\r\n\r\n";
  std::vector<int> slow;
  for (int i = 0; i < 100; ++i) {
    slow.push_back(connect_raw());
    ::send(slow.back(), request.data(), 1, MSG_NOSIGNAL);
  }
  std::atomic<bool> stop{false};
  std::thread dribble([&] {
    for (std::size_t k = 1; !stop && k < request.size(); ++k) {
      for (const int fd : slow) ::send(fd, request.data() + k, 1, MSG_NOSIGNAL | MSG_DONTWAIT);
      for (int t = 0; t < 26 && !stop; ++t) std::this_thread::sleep_for(10ms);
    }
  });
  std::this_thread::sleep_for(1s);  // the slow clients are all connected and dribbling
  for (int i = 0; i < 3; ++i) {
    httplib::Client normal("127.0.0.1", port_);
    normal.set_read_timeout(30, 0);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = normal.Get("/api/live/status");
    const auto waited = std::chrono::steady_clock::now() - t0;
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_LT(waited, 1s) << "a normal request waited "
                          << std::chrono::duration_cast<std::chrono::milliseconds>(waited).count() << " ms";
  }
  stop = true;
  dribble.join();
  for (const int fd : slow) ::close(fd);
}

TEST_F(ServerTest, IncompleteRequestsAreAnswered408AtTheirDeadline) {
  ServerOptions o;
  o.header_timeout = 300ms;
  o.body_timeout = 300ms;
  start(o);
  // A header that never ends.
  int fd = connect_raw();
  const std::string head = "GET /api/live/status HTTP/1.1\r\nHost: " + host() + "\r\n";
  ::send(fd, head.data(), head.size(), MSG_NOSIGNAL);
  auto t0 = std::chrono::steady_clock::now();
  std::string reply = read_until_closed(fd, 10s);
  EXPECT_EQ(status_in(reply), 408) << reply;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s) << "closed at its deadline, not at the 10 s read timeout";
  ::close(fd);
  // A connection that sends nothing at all.
  fd = connect_raw();
  EXPECT_EQ(status_in(read_until_closed(fd, 10s)), 408);
  ::close(fd);
  // A body shorter than its Content-Length.
  fd = connect_raw();
  const std::string post = "POST /api/live/control HTTP/1.1\r\nHost: " + host() +
                           "\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n{\"action\":";
  ::send(fd, post.data(), post.size(), MSG_NOSIGNAL);
  reply = read_until_closed(fd, 10s);
  EXPECT_EQ(status_in(reply), 408) << reply;
  ::close(fd);
  EXPECT_TRUE(live_.status()["playing"].get<bool>()) << "nothing was applied";
  // A header that is too long.
  fd = connect_raw();
  const std::string huge = "GET / HTTP/1.1\r\nHost: " + host() + "\r\nX: " + std::string(20000, 'x');
  ::send(fd, huge.data(), huge.size(), MSG_NOSIGNAL);
  EXPECT_EQ(status_in(read_until_closed(fd, 10s)), 431);
  ::close(fd);
  auto r = client_->Get("/api/live/status");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST_F(ServerTest, AClientBeyondItsConnectionLimitLosesItsOldestWaitingConnection) {
  ServerOptions o;
  o.max_connections_per_client = 4;
  start(o);
  std::this_thread::sleep_for(200ms);  // start()'s own connection has been closed
  const std::string partial = "GET /api/live/status HTTP/1.1\r\n";
  std::vector<int> fds;
  for (int i = 0; i < 4; ++i) {
    fds.push_back(connect_raw());
    ::send(fds.back(), partial.data(), partial.size(), MSG_NOSIGNAL);
    std::this_thread::sleep_for(20ms);  // in this order
  }
  // A fifth connection, with a whole request: it is served, the oldest waiting one closed.
  const int fifth = connect_raw();
  const std::string whole = partial + "Host: " + host() + "\r\nConnection: close\r\n\r\n";
  ::send(fifth, whole.data(), whole.size(), MSG_NOSIGNAL);
  EXPECT_EQ(status_in(read_until_closed(fifth, 5s)), 200);
  const std::string dropped = read_until_closed(fds[0], 5s);
  EXPECT_EQ(status_in(dropped), 503) << dropped;
  // The other three are still open (nothing to read yet, no end of stream).
  for (std::size_t i = 1; i < fds.size(); ++i) {
    char c = 0;
    EXPECT_EQ(::recv(fds[i], &c, 1, MSG_DONTWAIT), -1) << i;
    EXPECT_EQ(errno, EAGAIN) << i;
  }
  for (const int fd : fds) ::close(fd);
  ::close(fifth);
}

TEST_F(ServerTest, StateChangesNeedAJsonBodyAndThisServersOrigin) {
  start();
  const std::string body = R"({"action": "pause"})";
  // A page elsewhere can send text/plain without a CORS preflight: refused.
  auto r = client_->Post("/api/live/control", body, "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 415);
  r = client_->Post("/api/live/control", body, "application/x-www-form-urlencoded");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 415);
  EXPECT_TRUE(live_.status()["playing"].get<bool>()) << "nothing was applied";
  // JSON from another origin (after a preflight this server never grants): refused.
  r = client_->Post("/api/live/control", {{"Origin", "http://evil.example"}}, body, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  r = client_->Post("/api/live/control", {{"Origin", "null"}}, body, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  r = client_->Post("/api/live/control", {{"Sec-Fetch-Site", "cross-site"}}, body, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  r = client_->Post("/api/live/place", {{"Origin", "http://evil.example"}}, R"({"what": "ball", "x": 0, "y": 0})",
                    "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_TRUE(live_.status()["playing"].get<bool>()) << "nothing was applied";
  // The page itself: same origin.
  r = client_->Post("/api/live/control", {{"Origin", "http://" + host()}, {"Sec-Fetch-Site", "same-origin"}}, body,
                    "application/json; charset=utf-8");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_FALSE(live_.status()["playing"].get<bool>());
}

TEST_F(ServerTest, RequestsNamingAnotherHostAreRefused) {
  ServerOptions o;
  o.allowed_hosts = {"trainer.lan"};
  start(o);
  const auto status_with_host = [&](const std::string& h) {
    const std::string reply = raw_request("GET /api/live/status HTTP/1.1\r\n" + (h.empty() ? "" : "Host: " + h + "\r\n") +
                                          "Connection: close\r\n\r\n");
    return status_in(reply);
  };
  const std::string port = std::to_string(port_);
  // DNS rebinding: a page of another name that resolves to 127.0.0.1.
  EXPECT_EQ(status_with_host("evil.example:" + port), 403);
  EXPECT_EQ(status_with_host("evil.example"), 403);
  EXPECT_EQ(status_with_host("127.0.0.1:1"), 403);
  EXPECT_EQ(status_with_host("127.0.0.1"), 403) << "port 80 is not ours";
  EXPECT_EQ(status_with_host("127.0.0.1.evil.example:" + port), 403);
  EXPECT_EQ(status_with_host(""), 403);
  EXPECT_EQ(status_with_host("127.0.0.1:" + port), 200);
  EXPECT_EQ(status_with_host("LOCALHOST:" + port), 200);
  EXPECT_EQ(status_with_host("[::1]:" + port), 200);
  EXPECT_EQ(status_with_host("trainer.lan:" + port), 200);
  EXPECT_EQ(check_bind_host("127.0.0.1"), "");
  EXPECT_EQ(check_bind_host("::1"), "");
  EXPECT_EQ(check_bind_host("0.0.0.0"), "");
  EXPECT_EQ(check_bind_host("localhost"), "");
  for (const char* bad : {"", "example.com", "127.0.0.1:80", "[::1]", "256.0.0.1"}) {
    EXPECT_NE(check_bind_host(bad).find("not an address to bind"), std::string::npos) << bad;
  }
}

TEST_F(ServerTest, SymbolicLinksThatLeaveTheServedDirectoryAreRefused) {
  ScratchDir dir;
  dir.write("records/index.json", R"({"episodes": []})");
  dir.write("records/episode_0000.json", R"({"frames": []})");
  dir.write("secret.json", R"({"secret": 1})");
  dir.write("run/eval.json", R"({"learned": {}})");
  fs::create_symlink(dir.path() / "secret.json", dir.path() / "records/leak.json");
  fs::create_symlink("episode_0000.json", dir.path() / "records/alias.json");
  fs::create_symlink(dir.path() / "secret.json", dir.path() / "run/metrics.csv");
  ServerOptions o;
  o.records = dir.path() / "records";
  o.run = RunSource{dir.path() / "run", server_exp1()};
  start(o);
  EXPECT_EQ(status_of("/api/records/leak.json"), 403);
  EXPECT_EQ(status_of("/api/records/alias.json"), 200) << "a link inside the directory is followed";
  EXPECT_EQ(status_of("/api/run/metrics"), 403);
  EXPECT_EQ(status_of("/api/run/eval"), 200);
  const std::string reply = raw_request("GET /api/records/leak.json HTTP/1.1\r\nHost: " + host() +
                                        "\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(reply.find("secret"), std::string::npos) << reply;
  // Not a regular file: a FIFO would block a plain read for ever.
  ASSERT_EQ(::mkfifo((dir.path() / "records/pipe.json").c_str(), 0644), 0);
  EXPECT_EQ(status_of("/api/records/pipe.json"), 403);
}

TEST_F(ServerTest, ValueMapsAreComputedOneAtATimeWithAShortQueueAndACache) {
  ScratchDir dir;
  const ViewerExperiment x = server_exp1();
  ServerOptions o;
  o.run = RunSource{dir.path() / "run", x};
  o.value_map_queue = 1;
  fs::create_directories(dir.path() / "run");
  rl::save_model(dir.path() / "run/model.sslrl", rl::Mlp(x.mlp_shapes.front(), 3), rl::ModelInfo{});
  start(o);
  // 40 parallel 200 x 200 maps: before, they took the server from 14 MB to 481 MB and stalled
  // other requests for seconds. Now one is computed, one waits, the rest get 503 at once.
  constexpr int kRequests = 40;
  std::vector<int> statuses(kRequests, 0);
  std::vector<std::thread> clients;
  std::atomic<int> ready{0};
  for (int i = 0; i < kRequests; ++i) {
    clients.emplace_back([&, i] {
      httplib::Client c("127.0.0.1", port_);
      c.set_read_timeout(60, 0);
      ++ready;
      while (ready < kRequests) std::this_thread::yield();
      const auto r = c.Get(fmt::format("/api/run/value_map?vary=agent&bx={}&nx=200&ny=200", 0.01 * i));
      statuses[static_cast<std::size_t>(i)] = r ? r->status : -1;
    });
  }
  // Meanwhile, other requests are answered.
  while (ready < kRequests) std::this_thread::yield();
  for (int i = 0; i < 3; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = client_->Get("/api/live/status");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
  }
  for (auto& t : clients) t.join();
  const int ok = static_cast<int>(std::count(statuses.begin(), statuses.end(), 200));
  const int busy = static_cast<int>(std::count(statuses.begin(), statuses.end(), 503));
  EXPECT_EQ(ok + busy, kRequests);
  EXPECT_GE(ok, 1);
  EXPECT_GE(busy, 1) << "40 maps at once cannot all have been admitted";
  // A repeated map comes from the cache; a new model file is a new map.
  const std::string query = "/api/run/value_map?vary=ball&x=0.5&nx=20&ny=10";
  auto a = client_->Get(query);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->get_header_value("X-Cache"), "miss");
  auto b = client_->Get(query);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->get_header_value("X-Cache"), "hit");
  EXPECT_EQ(a->body, b->body);
  std::this_thread::sleep_for(20ms);
  rl::ModelInfo later;
  later.episodes = 500;
  rl::save_model(dir.path() / "run/model.sslrl", rl::Mlp(x.mlp_shapes.front(), 4), later);
  auto c = client_->Get(query);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->get_header_value("X-Cache"), "miss");
  EXPECT_EQ(json::parse(c->body)["episodes"], 500);
}

TEST(MetricsCsv, ParsesRowsOfNumbersAndSkipsBrokenOnes) {
  const json j = metrics_csv_to_json("a,b\r\n1,2\r\nx,3\n4\n5,6\n7,");
  EXPECT_EQ(j["columns"], json({"a", "b"}));
  EXPECT_EQ(j["rows"], json({{1, 2}, {5, 6}}));
}

}  // namespace
}  // namespace sslrl::web
