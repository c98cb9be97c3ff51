// sslrl sim-server, play, eval --external and replay as separate processes talking UDP over
// the loopback interface only, on free ports, each process bounded in time and always killed.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "net/codec.hpp"
#include "net/referee.hpp"
#include "net/ssl_log.hpp"
#include "net/udp.hpp"
#include "test_util.hpp"

namespace sslrl::app {
namespace {

using namespace std::chrono_literals;

// A child process running sslrl with stdout and stderr in files; killed when destroyed.
class Process {
 public:
  Process(const testing::ScratchDir& dir, const std::string& name, const std::vector<std::string>& args)
      : out_(dir.file(name + ".out")), err_(dir.file(name + ".err")) {
    pid_ = fork();
    if (pid_ == 0) {
      std::freopen(out_.c_str(), "w", stdout);
      std::freopen(err_.c_str(), "w", stderr);
      std::vector<char*> argv;
      std::string bin = SSLRL_BINARY;
      argv.push_back(bin.data());
      std::vector<std::string> copy = args;
      for (std::string& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(bin.c_str(), argv.data());
      _exit(127);
    }
  }
  ~Process() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  // Exit code, or nullopt if still running after `timeout` (then the test kills it).
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(10ms);
    }
    return std::nullopt;
  }
  void terminate() { kill(pid_, SIGTERM); }
  std::string out() const { return testing::read_file(out_); }
  std::string err() const { return testing::read_file(err_); }
  // Waits until stdout contains `needle` and a line end after it; returns all of stdout.
  std::optional<std::string> wait_for_text(const std::string& needle, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      const std::string text = out();
      const std::size_t at = text.find(needle);
      if (at != std::string::npos && text.find('\n', at) != std::string::npos) return text;
      std::this_thread::sleep_for(20ms);
    }
    return std::nullopt;
  }

 private:
  std::string out_, err_;
  pid_t pid_ = -1;
  bool exited_ = false;
};

// A free loopback UDP port for a client to bind, held bound until release(). A port that is
// only looked up and closed at once can be handed straight back by the kernel to a process
// started next for a socket of its own on port 0 (a server's grSim port once took the vision
// port a test had just picked, and play could not bind it), so a test releases it only after
// the server it starts has bound all of its ports.
struct ReservedPort {
  net::UdpSocket socket = net::UdpSocket::bind({net::kLoopback, 0});
  std::uint16_t port = socket.local_port();
  void release() { socket = net::UdpSocket(); }
};

// The integer after `key` and one ' ' or '=' in `text` ("malformed 3", "blue=10301"), or -1.
// (No std::regex: GCC 12 warns inside it under the sanitizer build's -O2.)
long number_after(const std::string& text, const std::string& key) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return -1;
  std::size_t p = at + key.size();
  if (p < text.size() && (text[p] == ' ' || text[p] == '=')) ++p;
  long v = 0;
  bool any = false;
  for (; p < text.size() && text[p] >= '0' && text[p] <= '9'; ++p, any = true) v = 10 * v + (text[p] - '0');
  return any ? v : -1;
}

struct Server {
  std::unique_ptr<Process> process;
  int control = 0, blue = 0, yellow = 0, grsim = 0;
  std::uint16_t vision = 0;
};

// Starts sslrl sim-server on loopback with every port free; vision unicast to a free port.
// The reserved ports (the vision port and the test's `held` ones) are released once the server
// has bound its own, for the clients the test starts next.
Server start_server(const testing::ScratchDir& dir, std::vector<std::string> extra,
                    std::initializer_list<ReservedPort*> held = {}) {
  Server s;
  ReservedPort vision;
  s.vision = vision.port;
  std::vector<std::string> args = {"sim-server", "--localhost", "--vision-address", "127.0.0.1:" + std::to_string(s.vision),
                                   "--control-port", "0", "--blue-port", "0", "--yellow-port", "0", "--grsim-port", "0"};
  // Tracked vision stays off the official multicast port unless a test asks for it (another
  // test's client could hear it).
  if (std::find(extra.begin(), extra.end(), "--tracked-address") == extra.end()) {
    args.insert(args.end(), {"--tracked-address", "none"});
  }
  args.insert(args.end(), extra.begin(), extra.end());
  s.process = std::make_unique<Process>(dir, "server", args);
  if (const auto text = s.process->wait_for_text("ports: control=", 10s)) {
    const std::string ports = text->substr(text->find("ports: "));
    s.control = static_cast<int>(number_after(ports, "control"));
    s.blue = static_cast<int>(number_after(ports, "blue"));
    s.yellow = static_cast<int>(number_after(ports, "yellow"));
    s.grsim = static_cast<int>(number_after(ports, "grsim"));
  }
  vision.release();
  for (ReservedPort* p : held) p->release();
  return s;
}

std::string vision_arg(const Server& s) { return "127.0.0.1:" + std::to_string(s.vision); }
std::string port_arg(int port) { return "127.0.0.1:" + std::to_string(port); }

// "malformed 3" -> 3 from the server's counters line.
long counter(const std::string& out, const std::string& name) {
  const std::size_t at = out.find("counters: ");
  return at == std::string::npos ? -1 : number_after(out.substr(at), name);
}

TEST(NetCommands, HandcodedShooterScoresThroughTheUdpPath) {
  testing::ScratchDir dir;
  Server server = start_server(dir, {"--field", "div_b", "--blue", "1", "--yellow", "0", "--ball", "2.5,0.3",
                                     "--speed", "4", "--duration", "120"});
  ASSERT_GT(server.blue, 0) << server.process->out() << server.process->err();
  Process play(dir, "play", {"play", "--skill", "handcoded-shoot", "--vision", vision_arg(server), "--control",
                             port_arg(server.blue), "--until-goal", "--duration", "60"});
  const auto rc = play.wait(70s);
  ASSERT_TRUE(rc) << "play did not finish";
  EXPECT_EQ(*rc, 0) << play.out() << play.err();
  EXPECT_NE(play.out().find("goal after"), std::string::npos) << play.out();
  server.process->terminate();
  ASSERT_EQ(server.process->wait(10s), 0) << server.process->err();
  const std::string out = server.process->out();
  EXPECT_GT(counter(out, "robot commands"), 10) << out;
  EXPECT_EQ(counter(out, "malformed"), 0) << out;
}

TEST(NetCommands, VisionOverMulticastOnLoopbackReachesPlay) {
  testing::ScratchDir dir;
  ReservedPort reserved;
  const std::uint16_t port = reserved.port;
  reserved.release();
  const std::string group = "224.5.23.2:" + std::to_string(port);
  // The probe also holds the port (as ReservedPort would) until the server has bound its own.
  net::UdpSocket probe;
  try {
    probe = net::UdpSocket::multicast_receiver({0xE0051702, port}, net::kLoopback);
  } catch (const std::system_error& e) {
    GTEST_SKIP() << "no multicast on loopback here: " << e.what();
  }
  Process server(dir, "server", {"sim-server", "--localhost", "--vision-address", group, "--control-port", "0", "--blue-port",
                                 "0", "--yellow-port", "0", "--grsim-port", "0", "--blue", "1", "--yellow", "0", "--ball",
                                 "2.0,0", "--speed", "4", "--duration", "120", "--tracked-address", "none"});
  const auto text = server.wait_for_text("ports: control=", 10s);
  ASSERT_TRUE(text) << server.err();
  probe = net::UdpSocket();
  Process play(dir, "play", {"play", "--vision", group, "--vision-interface", "127.0.0.1", "--control",
                             port_arg(static_cast<int>(number_after(text->substr(text->find("ports: ")), "blue"))),
                             "--until-goal", "--duration", "60"});
  ASSERT_EQ(play.wait(70s), 0) << play.out() << play.err();
  server.terminate();
  EXPECT_EQ(server.wait(10s), 0);
}

TEST(NetCommands, HandcodedShooterScoresThroughTheGrsimPort) {
  testing::ScratchDir dir;
  Server server = start_server(dir, {"--blue", "1", "--yellow", "0", "--ball", "2.5,-0.3", "--speed", "4", "--duration", "120"});
  ASSERT_GT(server.grsim, 0) << server.process->err();
  Process play(dir, "play", {"play", "--protocol", "grsim", "--vision", vision_arg(server), "--control",
                             port_arg(server.grsim), "--until-goal", "--duration", "60"});
  const auto rc = play.wait(70s);
  ASSERT_TRUE(rc);
  EXPECT_EQ(*rc, 0) << play.out() << play.err();
  server.process->terminate();
  ASSERT_EQ(server.process->wait(10s), 0);
  EXPECT_GT(counter(server.process->out(), "grSim packets"), 10) << server.process->out();
}

TEST(NetCommands, LearnedModelPlaysThroughTheUdpPath) {
  testing::ScratchDir dir;
  // A briefly trained model: this checks the client path (state from the tracker, the task's
  // actions held for decision_steps frames), not the skill's quality.
  Process train(dir, "train", {"train", SSLRL_EXP1_CONFIG, "--episodes", "100", "--out", dir.file("run"), "--quiet",
                               "--no-baseline", "--threads", "2"});
  ASSERT_EQ(train.wait(120s), 0) << train.err();
  Server server = start_server(dir, {"--field", "thesis", "--blue", "1", "--yellow", "0", "--ball", "1.5,0", "--speed", "4",
                                     "--duration", "120"});
  ASSERT_GT(server.blue, 0);
  Process play(dir, "play", {"play", "--skill", dir.file("run/model.sslrl"), "--config", SSLRL_EXP1_CONFIG, "--field", "thesis",
                             "--vision", vision_arg(server), "--control", port_arg(server.blue), "--duration", "1.5"});
  ASSERT_EQ(play.wait(30s), 0) << play.out() << play.err();
  const std::string out = play.out();
  EXPECT_GT(number_after(out, "commands sent"), 30) << out;  // 1.5 s at 4x real time is 360 frames
  server.process->terminate();
  ASSERT_EQ(server.process->wait(10s), 0);
  EXPECT_GT(counter(server.process->out(), "robot commands"), 30);
  // A damaged model file is bad input.
  testing::write_file(dir.file("bad.sslrl"), "not a model");
  Process bad(dir, "bad", {"play", "--skill", dir.file("bad.sslrl")});
  EXPECT_EQ(bad.wait(10s), 2) << bad.err();
}

TEST(NetCommands, SuccessRateOverUdpMatchesInProcessWithinTheInterval) {
  testing::ScratchDir dir;
  // Experiment 1 plays on the thesis field. 5x real time keeps the 50 episodes short and still
  // leaves the client 3 ms per frame on a loaded machine.
  Server server = start_server(dir, {"--field", "thesis", "--blue", "1", "--yellow", "0", "--speed", "5", "--duration", "3000"});
  ASSERT_GT(server.control, 0) << server.process->err();
  const std::string json = dir.file("external.json");
  Process eval(dir, "eval", {"eval", SSLRL_EXP1_CONFIG, "--policy", "handcoded", "--episodes", "50", "--external",
                             port_arg(server.control), "--control", port_arg(server.blue), "--vision", vision_arg(server),
                             "--json", json, "--log", dir.file("received.log")});
  const auto rc = eval.wait(170s);
  ASSERT_TRUE(rc) << "eval did not finish";
  ASSERT_EQ(*rc, 0) << eval.out() << eval.err();
  const auto j = nlohmann::json::parse(testing::read_file(json));
  const double ours = j["sslrl"]["success_rate"];
  const double theirs = j["external"]["success_rate"];
  EXPECT_EQ(j["external"]["episodes"], 50);
  // The UDP rate lies within the in-process rate's 95% Wilson interval.
  EXPECT_GE(theirs, j["sslrl"]["ci95"][0].get<double>()) << "in-process " << ours << "\n" << eval.out();
  EXPECT_LE(theirs, j["sslrl"]["ci95"][1].get<double>()) << "in-process " << ours << "\n" << eval.out();
  EXPECT_TRUE(j["agree"].get<bool>());
  // The vision the eval received, as an SSL log: one record per packet, each a wrapper packet.
  const net::LogContents received = net::read_log(dir.file("received.log"));
  EXPECT_GT(received.records.size(), 50u * 60u);  // well over a second of frames per episode
  EXPECT_TRUE(net::decode_vision(received.records.front().message));
  server.process->terminate();
  EXPECT_EQ(server.process->wait(10s), 0);
  EXPECT_EQ(counter(server.process->out(), "simulator commands") >= 50, true) << server.process->out();
}

TEST(NetCommands, ExternalEvalRefusesASimulatorOnAnotherField) {
  testing::ScratchDir dir;
  Server server = start_server(dir, {"--field", "div_b", "--blue", "1", "--yellow", "0", "--speed", "4", "--duration", "60"});
  ASSERT_GT(server.control, 0);
  Process eval(dir, "eval", {"eval", "--policy", "handcoded", "--episodes", "2", "--external", port_arg(server.control),
                             "--control", port_arg(server.blue), "--vision", vision_arg(server)});
  const auto rc = eval.wait(30s);
  ASSERT_TRUE(rc);
  EXPECT_EQ(*rc, 2);
  EXPECT_NE(eval.err().find("--field thesis"), std::string::npos) << eval.err();
}

// Sends a datagram and waits for the server's answer on the same socket.
std::optional<std::string> exchange(const net::UdpSocket& s, int port, const std::string& bytes) {
  s.send_to({net::kLoopback, static_cast<std::uint16_t>(port)}, bytes);
  const net::UdpSocket* socks[] = {&s};
  if (!net::wait_readable(socks, 5.0)) return std::nullopt;
  std::vector<char> buf(net::kMaxMessageBytes + 1);
  const auto d = s.receive(buf);
  if (!d) return std::nullopt;
  return std::string(buf.data(), d->size);
}

TEST(NetCommands, MalformedPacketsAreAnsweredAndTheServerKeepsAnswering) {
  testing::ScratchDir dir;
  Server server = start_server(dir, {"--blue", "2", "--yellow", "2", "--speed", "2", "--duration", "600"});
  ASSERT_GT(server.control, 0);
  net::UdpSocket s = net::UdpSocket::bind({net::kLoopback, 0});
  auto to = [](int port) { return net::Endpoint{net::kLoopback, static_cast<std::uint16_t>(port)}; };

  net::RobotControl rc;
  net::WireRobotCommand w;
  w.id = 1;
  w.move = net::MoveKind::local;
  w.velocity = {1.0, 0.0};
  rc.commands.push_back(w);
  const std::string good = net::encode(rc);
  net::GrsimPacket g;
  g.commands = net::GrsimCommands{1.0, false, {}};
  const std::string huge(60000, '\x0a');  // fits a datagram; not a message
  std::mt19937 rng(5);
  std::string noise(300, '\0');
  for (char& c : noise) c = static_cast<char>(rng());

  // Every port of the simulation protocol answers what it cannot read (as the ER-Force
  // simulator does, with an UNREADABLE error); grSim's port answers nothing, as grSim.
  int expect_malformed = 0;
  s.send_to(to(server.blue), std::string_view(good).substr(0, good.size() - 1)), ++expect_malformed;  // truncated
  s.send_to(to(server.yellow), net::encode(g)), ++expect_malformed;                                  // wrong type
  s.send_to(to(server.control), std::string("\x0a\x05\x0a\x03", 4)), ++expect_malformed;            // cut inside a field
  s.send_to(to(server.control), huge), ++expect_malformed;
  s.send_to(to(server.blue), huge), ++expect_malformed;
  s.send_to(to(server.grsim), noise), ++expect_malformed;                                            // noise
  std::vector<char> buf(net::kMaxMessageBytes + 1);
  int unreadable = 0;
  const net::UdpSocket* socks[] = {&s};
  while (unreadable < expect_malformed - 1 && net::wait_readable(socks, 5.0)) {
    while (auto d = s.receive(buf)) {
      const auto r = net::decode_robot_control_response(std::string_view(buf.data(), d->size));
      ASSERT_TRUE(r);
      ASSERT_EQ(r->errors.size(), 1u);
      EXPECT_EQ(r->errors[0].code, "UNREADABLE");
      ++unreadable;
    }
  }
  EXPECT_EQ(unreadable, expect_malformed - 1);

  // Still alive: a teleport gets its (empty) answer, a geometry change its error.
  net::SimulatorCommand tele;
  net::SimulatorControl ctl;
  ctl.ball = net::TeleportBall{1.0, 0.5, std::nullopt, 0.0, 0.0, std::nullopt};
  tele.control = ctl;
  const auto answer = exchange(s, server.control, net::encode(tele));
  ASSERT_TRUE(answer) << "no answer from the control port";
  const auto resp = net::decode_simulator_response(*answer);
  ASSERT_TRUE(resp);
  EXPECT_TRUE(resp->errors.empty());
  net::SimulatorCommand cfg;
  cfg.config = net::SimulatorConfig{};
  cfg.config->geometry = net::FieldGeometry{};
  const auto refused = net::decode_simulator_response(exchange(s, server.control, net::encode(cfg)).value_or(""));
  ASSERT_TRUE(refused);
  ASSERT_EQ(refused->errors.size(), 1u);
  EXPECT_EQ(refused->errors[0].code, "UNSUPPORTED_GEOMETRY_CHANGE");
  // A valid message near the UDP maximum (a 60 KB custom realism type) is read and answered.
  net::SimulatorCommand big;
  big.config = net::SimulatorConfig{};
  big.config->realism = net::RealismConfig{{{"type.googleapis.com/team.BigConfig", std::string(60000, 'x')}}};
  const std::string big_bytes = net::encode(big);
  ASSERT_GT(big_bytes.size(), 60000u);
  ASSERT_LE(big_bytes.size(), net::kMaxMessageBytes);
  const auto big_answer = net::decode_simulator_response(exchange(s, server.control, big_bytes).value_or(""));
  ASSERT_TRUE(big_answer);
  ASSERT_FALSE(big_answer->errors.empty());
  EXPECT_EQ(big_answer->errors[0].code, "UNSUPPORTED_CUSTOM_TYPE");
  EXPECT_NE(big_answer->errors[0].message.find("team.BigConfig"), std::string::npos);
  // Wheel velocities: unsupported, said so.
  net::RobotControl wheels;
  net::WireRobotCommand wc;
  wc.id = 0;
  wc.move = net::MoveKind::wheel;
  wheels.commands.push_back(wc);
  const auto wr = net::decode_robot_control_response(exchange(s, server.blue, net::encode(wheels)).value_or(""));
  ASSERT_TRUE(wr);
  ASSERT_EQ(wr->errors.size(), 1u);
  EXPECT_EQ(wr->errors[0].code, "UNSUPPORTED_WHEEL_VELOCITY");
  ASSERT_EQ(wr->feedback.size(), 1u);
  EXPECT_EQ(wr->feedback[0].id, 0);

  server.process->terminate();
  ASSERT_EQ(server.process->wait(10s), 0) << server.process->err();
  const std::string out = server.process->out();
  EXPECT_EQ(counter(out, "malformed"), expect_malformed) << out;
  EXPECT_EQ(counter(out, "oversized"), 0) << out;
}

TEST(NetCommands, ServerLogReadsBackAndReplaysVisionAndTrackedVision) {
  testing::ScratchDir dir;
  // gzip-compressed, as ssl-go-tools writes a .log.gz.
  const std::string log = dir.file("server.log.gz");
  net::UdpSocket tracked_rx = net::UdpSocket::bind({net::kLoopback, 0});
  Server server = start_server(dir, {"--blue", "3", "--yellow", "3", "--speed", "10", "--duration", "2", "--log", log,
                                     "--tracked-address", port_arg(tracked_rx.local_port())});
  ASSERT_GT(server.control, 0);
  ASSERT_EQ(server.process->wait(30s), 0) << server.process->err();
  const long sent = counter(server.process->out(), "vision packets");
  const long tracked_sent = counter(server.process->out(), "tracked packets");
  const net::LogContents c = net::read_log(log);
  const double read_at = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  EXPECT_TRUE(c.compressed);
  ASSERT_EQ(static_cast<long>(c.records.size()), sent + tracked_sent);
  EXPECT_FALSE(c.truncated);
  int detections = 0, geometries = 0, tracked = 0;
  std::optional<double> last_camera_time;
  for (const net::LogRecord& r : c.records) {
    if (r.type == 5) {
      const auto t = net::decode_tracked(r.message);
      ASSERT_TRUE(t && t->frame);
      EXPECT_EQ(t->frame->robots.size(), 6u);
      ++tracked;
      continue;
    }
    EXPECT_EQ(r.type, 4);
    const auto p = net::decode_vision(r.message);
    ASSERT_TRUE(p);
    if (p->detection) {
      ++detections;
      EXPECT_EQ(p->detection->robots.size(), 6u);
      // The camera clock is the simulated clock: one control step per frame at any --speed.
      ASSERT_TRUE(p->detection->t_capture_camera);
      if (last_camera_time) {
        EXPECT_NEAR(*p->detection->t_capture_camera - *last_camera_time, 1.0 / 60.0, 1e-6);
      }
      last_camera_time = p->detection->t_capture_camera;
      // The capture time is the wall clock (which the simulated clock outruns at 10x): never
      // later than now.
      EXPECT_LE(p->detection->t_capture, p->detection->t_sent);
      EXPECT_LE(p->detection->t_sent, read_at);
    }
    geometries += p->geometry ? 1 : 0;
  }
  EXPECT_EQ(detections, 121);  // frame 0 and 120 steps of 2 s
  EXPECT_EQ(geometries, 3);    // at 0, 1 and 2 s
  EXPECT_EQ(tracked, detections);

  net::UdpSocket rx = net::UdpSocket::bind({net::kLoopback, 0});
  std::vector<char> buf(net::kMaxMessageBytes + 1);
  while (tracked_rx.receive(buf)) {
  }
  Process replay(dir, "replay", {"replay", log, "--vision", port_arg(rx.local_port()), "--tracked",
                                 port_arg(tracked_rx.local_port()), "--speed", "20"});
  ASSERT_EQ(replay.wait(30s), 0) << replay.err();
  EXPECT_NE(replay.out().find(std::to_string(sent + tracked_sent) + " records"), std::string::npos) << replay.out();
  EXPECT_NE(replay.out().find("(gzip)"), std::string::npos) << replay.out();
  std::vector<std::string> got, got_tracked;
  while (auto d = rx.receive(buf)) got.emplace_back(buf.data(), d->size);
  while (auto d = tracked_rx.receive(buf)) got_tracked.emplace_back(buf.data(), d->size);
  ASSERT_EQ(static_cast<long>(got.size()), sent);
  ASSERT_EQ(static_cast<long>(got_tracked.size()), tracked_sent);
  std::size_t v = 0, t = 0;
  for (const net::LogRecord& r : c.records) EXPECT_EQ(r.type == 5 ? got_tracked[t++] : got[v++], r.message);
}

// Where the robot and the ball were in each frame of a server log, on the simulated clock.
struct Seen {
  double t = 0.0;  // s since the first frame (camera clock = simulated time)
  sim::Vec2 robot, ball;
};

// Whether the ball was ever seen inside the goal at `side` (+1: +x, -1: -x) of a div B field
// (it may bounce out again before the simulator stops).
bool ball_entered_goal(const std::vector<Seen>& s, int side) {
  for (const Seen& q : s) {
    if (side * q.ball.x > 4.5 && std::abs(q.ball.y) < 0.5) return true;
  }
  return false;
}

std::vector<Seen> seen_in(const net::LogContents& log, sim::Team team, int id) {
  std::vector<Seen> out;
  std::optional<double> t0;
  for (const net::LogRecord& r : log.records) {
    if (r.type != 4) continue;
    const auto p = net::decode_vision(r.message);
    if (!p || !p->detection || !p->detection->t_capture_camera || p->detection->balls.empty()) continue;
    if (!t0) t0 = p->detection->t_capture_camera;
    for (const net::DetectedRobot& d : p->detection->robots) {
      if (d.team == team && d.id == id) out.push_back({*p->detection->t_capture_camera - *t0, d.pos, p->detection->balls[0].pos});
    }
  }
  return out;
}

// Largest speed (m/s) between consecutive frames with from <= t < to.
double max_speed(const std::vector<Seen>& s, double from, double to) {
  double v = 0.0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s[i - 1].t < from || s[i].t >= to || s[i].t <= s[i - 1].t) continue;
    v = std::max(v, sim::norm(s[i].robot - s[i - 1].robot) / (s[i].t - s[i - 1].t));
  }
  return v;
}

double min_ball_distance(const std::vector<Seen>& s, double from, double to) {
  double d = 1e9;
  for (const Seen& x : s) {
    if (x.t >= from && x.t < to) d = std::min(d, sim::norm(x.robot - x.ball));
  }
  return d;
}

TEST(NetCommands, PlayObeysARefereeSequenceOfHaltStopAndNormalStart) {
  testing::ScratchDir dir;
  const std::string log = dir.file("server.log");
  ReservedPort referee;
  const std::uint16_t referee_port = referee.port;
  // Simulated seconds: HALT while play starts, STOP (the robot walks toward the ball), HALT
  // while it walks, STOP again, then NORMAL_START (the shot).
  const double stop1 = 1.0, halt = 3.5, stop2 = 6.0, start = 8.0;
  Server server = start_server(dir, {"--field", "div_b", "--blue", "1", "--yellow", "0", "--ball", "1.5,0", "--speed", "2",
                                     "--duration", "120", "--log", log, "--referee",
                                     "0:HALT,1:STOP,3.5:HALT,6:STOP,8:NORMAL_START", "--referee-address", port_arg(referee_port)},
                                {&referee});
  ASSERT_GT(server.blue, 0) << server.process->err();
  Process play(dir, "play", {"play", "--vision", vision_arg(server), "--control", port_arg(server.blue), "--referee",
                             port_arg(referee_port), "--until-goal", "--duration", "60"});
  const auto rc = play.wait(70s);
  ASSERT_TRUE(rc) << "play did not finish";
  EXPECT_EQ(*rc, 0) << play.out() << play.err();
  const std::string out = play.out();
  for (const char* line : {"referee: HALT", "referee: STOP", "referee: NORMAL_START", "goal after"}) {
    EXPECT_NE(out.find(line), std::string::npos) << line << "\n" << out;
  }
  server.process->terminate();
  ASSERT_EQ(server.process->wait(10s), 0) << server.process->err();
  const net::LogContents c = net::read_log(log);
  int referee_records = 0;
  for (const net::LogRecord& r : c.records) referee_records += r.type == 3 && net::decode_referee(r.message) ? 1 : 0;
  EXPECT_GT(referee_records, 50);  // every 0.1 s of simulated time, in the server's log too
  const std::vector<Seen> s = seen_in(c, sim::Team::blue, 0);
  ASSERT_GT(s.size(), static_cast<std::size_t>(start * 60));
  ASSERT_GT(s.back().t, start);
  // A reaction takes a frame or two of vision; the rules allow 2 s to stop after HALT.
  const double react = 0.25;
  EXPECT_LT(max_speed(s, 0.0, stop1), 1e-6) << "moved before the first STOP";
  EXPECT_GT(max_speed(s, stop1, halt), 0.5) << "never moved under STOP: the test shows nothing";
  EXPECT_LE(max_speed(s, stop1, halt + react), 1.5) << "too fast under STOP";
  EXPECT_LT(max_speed(s, halt + 2.0, stop2), 1e-6) << "still moving 2 s after HALT";
  EXPECT_LE(max_speed(s, stop2, start + react), 1.5);
  EXPECT_GE(min_ball_distance(s, stop1, start + react), 0.5) << "closer than 0.5 m to the ball under STOP";
  EXPECT_LT(min_ball_distance(s, start, s.back().t + 1.0), 0.3) << "did not go for the ball after NORMAL_START";
}

TEST(NetCommands, PlayAttacksTheGoalTheRefereeOrAttackOptionGives) {
  testing::ScratchDir dir;
  // blue_team_on_positive_half = true: blue defends +x and attacks -x.
  ReservedPort referee;
  const std::uint16_t referee_port = referee.port;
  Server server = start_server(dir, {"--field", "div_b", "--blue", "1", "--yellow", "0", "--ball", "-2.0,0.3", "--speed", "4",
                                     "--duration", "120", "--referee", "0:NORMAL_START", "--referee-address",
                                     port_arg(referee_port), "--blue-attacks", "-x", "--log", dir.file("server.log")},
                                {&referee});
  ASSERT_GT(server.blue, 0) << server.process->err();
  Process play(dir, "play", {"play", "--vision", vision_arg(server), "--control", port_arg(server.blue), "--referee",
                             port_arg(referee_port), "--until-goal", "--duration", "60"});
  ASSERT_EQ(play.wait(70s), 0) << play.out() << play.err();
  EXPECT_NE(play.out().find("attacking -x"), std::string::npos) << play.out();
  std::this_thread::sleep_for(300ms);  // the server logs a few more frames of the ball in the goal
  server.process->terminate();
  ASSERT_EQ(server.process->wait(10s), 0);
  const std::vector<Seen> s = seen_in(net::read_log(dir.file("server.log")), sim::Team::blue, 0);
  ASSERT_FALSE(s.empty());
  EXPECT_TRUE(ball_entered_goal(s, -1)) << "the ball never went into the -x goal";
  EXPECT_FALSE(ball_entered_goal(s, +1));

  // Without a referee, --attack -x says the same.
  testing::ScratchDir dir2;  // start_server's output files are per directory
  Server again = start_server(dir2, {"--field", "div_b", "--blue", "1", "--yellow", "0", "--ball", "-2.0,-0.3", "--speed", "4",
                                    "--duration", "120", "--log", dir2.file("again.log")});
  ASSERT_GT(again.blue, 0);
  Process play2(dir2, "play2", {"play", "--vision", vision_arg(again), "--control", port_arg(again.blue), "--referee", "none",
                               "--attack", "-x", "--until-goal", "--duration", "60"});
  ASSERT_EQ(play2.wait(70s), 0) << play2.out() << play2.err();
  std::this_thread::sleep_for(300ms);
  again.process->terminate();
  ASSERT_EQ(again.process->wait(10s), 0);
  const std::vector<Seen> s2 = seen_in(net::read_log(dir2.file("again.log")), sim::Team::blue, 0);
  ASSERT_FALSE(s2.empty());
  EXPECT_TRUE(ball_entered_goal(s2, -1));
  EXPECT_FALSE(ball_entered_goal(s2, +1));
}

TEST(NetCommands, PlayConsumesTrackedVisionFromTheOfficialPort) {
  testing::ScratchDir dir;
  try {
    net::UdpSocket probe = net::UdpSocket::multicast_receiver({0xE0051702, 10010}, net::kLoopback);
  } catch (const std::system_error& e) {
    GTEST_SKIP() << "no multicast on loopback here: " << e.what();
  }
  // Tracked vision to 224.5.23.2:10010 (the default); raw vision to a port nobody reads. Real
  // time: a tracker's timestamps are unix time, so the client sees wall-clock seconds.
  Server server = start_server(dir, {"--field", "div_b", "--blue", "1", "--yellow", "0", "--ball", "2.5,0.3", "--speed", "1",
                                     "--duration", "120", "--tracked-address", "224.5.23.2:10010"});
  ASSERT_GT(server.blue, 0) << server.process->err();
  Process play(dir, "play", {"play", "--vision-kind", "tracked", "--vision-interface", "127.0.0.1", "--referee", "none",
                             "--control", port_arg(server.blue), "--until-goal", "--duration", "60"});
  const auto rc = play.wait(70s);
  ASSERT_TRUE(rc) << "play did not finish";
  EXPECT_EQ(*rc, 0) << play.out() << play.err();
  EXPECT_NE(play.out().find("224.5.23.2:10010 (tracked)"), std::string::npos) << play.out();
  EXPECT_NE(play.out().find("goal after"), std::string::npos) << play.out();
  server.process->terminate();
  ASSERT_EQ(server.process->wait(10s), 0);
  EXPECT_GT(counter(server.process->out(), "tracked packets"), 60);
}

TEST(NetCommands, ReplayReadsAnIndexedLogWithItsTrueDuration) {
  testing::ScratchDir dir;
  const std::string path = dir.file("indexed.log");
  {
    net::LogWriter w(path);
    net::VisionPacket v;
    v.detection = net::DetectionFrame{};
    const std::string bytes = net::encode(v);
    std::vector<std::int64_t> offsets;
    for (int i = 0; i < 3; ++i) {
      offsets.push_back(16 + i * (16 + static_cast<std::int64_t>(bytes.size())));
      w.write({1700000000000000000 + i * 500000000LL, 4, bytes});
    }
    w.write(net::make_index_record(offsets));  // timestamp 0, as ssl-log-indexer writes it
  }
  Process replay(dir, "replay", {"replay", path});
  ASSERT_EQ(replay.wait(10s), 0) << replay.err();
  EXPECT_NE(replay.out().find("3 records over 1.00 s, index of 3 records (matches the records)"), std::string::npos)
      << replay.out();
}

TEST(NetCommands, EvalLogStampsCaptureTimesOnTheClockOfItsRecords) {
  testing::ScratchDir dir;
  const std::string log = dir.file("episodes.log.gz");
  Process eval(dir, "eval", {"eval", SSLRL_EXP1_CONFIG, "--policy", "handcoded", "--episodes", "2", "--log", log});
  ASSERT_EQ(eval.wait(60s), 0) << eval.err();
  const net::LogContents c = net::read_log(log);
  EXPECT_TRUE(c.compressed);
  int frames = 0;
  for (const net::LogRecord& r : c.records) {
    const auto p = net::decode_vision(r.message);
    ASSERT_TRUE(p);
    if (!p->detection) continue;
    ++frames;
    // The record's receive time is the frame's send time (ns), the world's vision latency
    // (realistic: 50 ms) after its capture.
    EXPECT_NEAR(static_cast<double>(r.timestamp_ns) * 1e-9, p->detection->t_sent, 1e-6);
    EXPECT_NEAR(p->detection->t_sent - p->detection->t_capture, 0.05, 1e-6);
    ASSERT_TRUE(p->detection->t_capture_camera);
    EXPECT_EQ(*p->detection->t_capture_camera, p->detection->t_capture);
  }
  EXPECT_GT(frames, 60);
}

TEST(NetCommands, BadAddressesAndFilesAreOneLineErrorsWithExitCode2) {
  testing::ScratchDir dir;
  const std::vector<std::vector<std::string>> cases = {
      {"play", "--vision", "nowhere:1"},
      {"play", "--control", "1.2.3:4"},
      {"sim-server", "--vision-address", "224.5.23.2"},
      {"sim-server", "--field", "moon"},
      {"replay", dir.file("missing.log")},
      {"eval", "--policy", "handcoded", "--external", "300.0.0.1:5"},
      {"eval", "--policy", "handcoded", "--vision", "127.0.0.1:5"},  // --vision without --external
      {"eval", "--policy", "handcoded", "--attack", "-x"},          // --attack without --external
      {"sim-server", "--referee", "1:KICK"},
      {"sim-server", "--referee", "2:STOP,1:HALT"},
      {"sim-server", "--referee", "HALT"},
      {"sim-server", "--tracked-address", "10010"},
      {"play", "--referee", "1.2.3.4.5"},
      {"play", "--attack", "up"},
      {"play", "--vision-kind", "filtered"},
  };
  // A port that is taken: the one a socket of this test holds.
  net::UdpSocket taken = net::UdpSocket::bind({net::kLoopback, 0});
  {
    Process p(dir, "taken", {"sim-server", "--localhost", "--control-port", std::to_string(taken.local_port()),
                             "--blue-port", "0", "--yellow-port", "0", "--grsim-port", "0", "--duration", "1"});
    ASSERT_EQ(p.wait(10s), 2) << p.out();
    EXPECT_NE(p.err().find("cannot bind"), std::string::npos) << p.err();
  }
  for (const auto& args : cases) {
    Process p(dir, "bad", args);
    const auto rc = p.wait(10s);
    ASSERT_TRUE(rc) << args[0];
    EXPECT_EQ(*rc, 2) << args[0] << " " << args[1];
    const std::string err = p.err();
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
}

}  // namespace
}  // namespace sslrl::app
