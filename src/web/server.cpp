#include "web/server.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <condition_variable>
#include <list>
#include <mutex>
#include <stdexcept>

#include "common/bounded_read.hpp"
#include "rl/learner.hpp"
#include "rl/model_file.hpp"
#include "tasks/value_map.hpp"
#include "web/assets.hpp"
#include "web/guarded_server.hpp"

namespace sslrl::web {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::uintmax_t kMaxServedFile = 64u << 20;  // bytes: larger run files are refused
constexpr int kMaxValueMapCells = 200;                // per axis

void send_error(httplib::Response& res, int status, std::string_view message) {
  res.status = status;
  res.set_content(json{{"error", message}}.dump(), "application/json");
}

void send_json(httplib::Response& res, const json& j) { res.set_content(j.dump(), "application/json"); }

// A file of a served directory by a fixed or plain name: 404 if it is missing, 403 if it is
// not a regular file, is larger than kMaxServedFile, or is reached through a symbolic link
// that leads out of the directory (a link inside it is followed).
struct ServedFile {
  int status = 200;
  std::string body;
  std::string error;
};

bool inside(const fs::path& dir, const fs::path& file, fs::path& resolved) {
  std::error_code ec;
  const fs::path root = fs::canonical(dir, ec);
  if (ec) return false;
  resolved = fs::canonical(file, ec);
  if (ec) return false;
  const fs::path rel = resolved.lexically_relative(root);
  return !rel.empty() && *rel.begin() != ".." && rel != ".";
}

ServedFile read_served_file(const fs::path& dir, std::string_view name) {
  const fs::path file = dir / name;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(file, ec)) || !fs::exists(file, ec)) return {404, {}, "not found"};
  fs::path resolved;
  if (!inside(dir, file, resolved)) return {403, {}, "refused: a link out of the served directory"};
  // O_NOFOLLOW on the resolved path: a link swapped in since is refused too.
  BoundedRead r = read_regular_file(resolved, kMaxServedFile, /*no_follow=*/true);
  if (!r.ok()) return {403, {}, "refused: the file " + r.error};
  return {200, std::move(r.bytes), {}};
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_ip_literal(const std::string& host) {
  unsigned char buf[sizeof(in6_addr)];
  return ::inet_pton(AF_INET, host.c_str(), buf) == 1 || ::inet_pton(AF_INET6, host.c_str(), buf) == 1;
}

// Which Host headers this server answers to: its bound address and port, localhost on a
// loopback or wildcard address, any IP literal on a wildcard address, and the names given.
// A page served from another name (DNS rebinding: attacker.example resolving to 127.0.0.1)
// sends that name and is refused.
class HostCheck {
 public:
  void configure(const std::string& bound, int port, const std::vector<std::string>& extra) {
    port_ = port;
    const std::string h = lower(bound);
    wildcard_ = h == "0.0.0.0" || h == "::";
    names_ = {h};
    if (wildcard_ || h == "127.0.0.1" || h == "::1" || h == "localhost") {
      names_.insert(names_.end(), {"localhost", "127.0.0.1", "::1"});
    }
    for (const std::string& e : extra) names_.push_back(lower(e));
  }
  bool allows(const std::string& header) const {
    std::string host = lower(header);
    int port = 80;
    if (!host.empty() && host.front() == '[') {  // [v6]:port
      const std::size_t close = host.find(']');
      if (close == std::string::npos) return false;
      const std::string rest = host.substr(close + 1);
      host = host.substr(1, close - 1);
      if (!rest.empty() && !parse_port(rest, port)) return false;
    } else if (const std::size_t colon = host.rfind(':'); colon != std::string::npos) {
      if (!parse_port(host.substr(colon), port)) return false;
      host.resize(colon);
    }
    if (host.empty() || port != port_) return false;
    if (wildcard_ && is_ip_literal(host)) return true;
    return std::find(names_.begin(), names_.end(), host) != names_.end();
  }

 private:
  static bool parse_port(const std::string& text, int& port) {  // ":8080"
    if (text.size() < 2 || text.size() > 6 || text[0] != ':') return false;
    port = 0;
    for (std::size_t i = 1; i < text.size(); ++i) {
      if (text[i] < '0' || text[i] > '9') return false;
      port = port * 10 + (text[i] - '0');
    }
    return port <= 65535;
  }
  int port_ = 0;
  bool wildcard_ = false;
  std::vector<std::string> names_;
};

// Value maps cost a batch of MLP passes over up to 200 x 200 states: one is computed at a
// time, `waiting` more may wait for their turn, and any beyond that get 503 at once.
class ValueMapQueue {
 public:
  explicit ValueMapQueue(int waiting) : max_waiting_(waiting) {}
  // True once it is this request's turn; false at once if the queue is full.
  bool enter() {
    std::unique_lock lock(mutex_);
    if (busy_ && waiting_ >= max_waiting_) return false;
    ++waiting_;
    cv_.wait(lock, [&] { return !busy_; });
    --waiting_;
    busy_ = true;
    return true;
  }
  void leave() {
    {
      const std::lock_guard lock(mutex_);
      busy_ = false;
    }
    cv_.notify_one();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool busy_ = false;
  int waiting_ = 0;
  int max_waiting_;
};

// The last value maps, by model file version and query: the dashboard asks for the same map
// every 3 s while the model does not change.
class ValueMapCache {
 public:
  explicit ValueMapCache(std::size_t capacity) : capacity_(capacity) {}
  std::optional<std::string> find(const std::string& key) {
    const std::lock_guard lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->first == key) {
        entries_.splice(entries_.begin(), entries_, it);  // most recently used first
        return it->second;
      }
    }
    return std::nullopt;
  }
  void put(const std::string& key, std::string value) {
    if (capacity_ == 0) return;
    const std::lock_guard lock(mutex_);
    entries_.emplace_front(key, std::move(value));
    while (entries_.size() > capacity_) entries_.pop_back();
  }

 private:
  std::mutex mutex_;
  std::list<std::pair<std::string, std::string>> entries_;
  std::size_t capacity_;
};

bool parse_double(const std::string& text, double& out) {
  try {
    std::size_t used = 0;
    out = std::stod(text, &used);
    return used == text.size() && std::isfinite(out);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

std::string check_bind_host(const std::string& host) {
  if (host == "localhost" || is_ip_literal(host)) return {};
  return fmt::format("'{}' is not an address to bind; allowed: an IPv4 or IPv6 address of this machine, "
                     "e.g. 127.0.0.1 (the default: this machine only), ::1, 0.0.0.0 (every interface), "
                     "or localhost",
                     host);
}

bool is_safe_record_name(std::string_view name) {
  if (name.empty() || name.size() > 128 || !name.ends_with(".json")) return false;
  if (name.find("..") != std::string_view::npos || name.front() == '.') return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

json metrics_csv_to_json(std::string_view csv) {
  json columns = json::array();
  json rows = json::array();
  std::size_t pos = 0;
  bool header = true;
  while (pos < csv.size()) {
    const std::size_t end = csv.find('\n', pos);
    if (end == std::string_view::npos) break;  // a line still being written
    std::string_view line = csv.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::size_t p = 0;
    while (true) {
      const std::size_t comma = line.find(',', p);
      cells.emplace_back(line.substr(p, comma == std::string_view::npos ? std::string_view::npos : comma - p));
      if (comma == std::string_view::npos) break;
      p = comma + 1;
    }
    if (header) {
      for (auto& c : cells) columns.push_back(c);
      header = false;
      continue;
    }
    if (cells.size() != columns.size()) continue;
    json row = json::array();
    bool ok = true;
    for (const auto& c : cells) {
      double v = 0;
      if (!parse_double(c, v)) ok = false;
      row.push_back(v);
    }
    if (ok) rows.push_back(std::move(row));
  }
  return {{"columns", std::move(columns)}, {"rows", std::move(rows)}};
}

GuardLimits guard_limits(const ServerOptions& o) {
  GuardLimits g;
  g.header_timeout = o.header_timeout;
  g.body_timeout = o.body_timeout;
  g.max_body_bytes = o.max_body;
  g.max_per_client = o.max_connections_per_client;
  g.workers = o.http_threads;
  return g;
}

struct ViewerServer::Impl {
  ServerOptions options;
  LiveSession& live;
  FrameHub& hub;
  GuardedServer server;
  HostCheck hosts;
  ValueMapQueue value_map_queue;
  ValueMapCache value_map_cache;

  // The run's network, reloaded when model.sslrl changes.
  std::mutex model_mutex;
  std::shared_ptr<const rl::LoadedModel> model;
  fs::file_time_type model_time{};
  std::uintmax_t model_size = 0;
  std::string model_version;  // time and size of the loaded file, for the value-map cache

  Impl(ServerOptions o, LiveSession& l, FrameHub& h)
      : options(std::move(o)),
        live(l),
        hub(h),
        server(guard_limits(options)),
        value_map_queue(options.value_map_queue),
        value_map_cache(static_cast<std::size_t>(std::max(0, options.value_map_cache))) {}

  std::shared_ptr<const rl::LoadedModel> run_model(std::string& error, std::string* version = nullptr) {
    const fs::path path = options.run->dir / "model.sslrl";
    std::error_code ec;
    const auto time = fs::last_write_time(path, ec);
    const auto size = ec ? 0 : fs::file_size(path, ec);
    if (ec) {
      error = "the run has no model.sslrl yet";
      return nullptr;
    }
    fs::path resolved;
    if (!inside(options.run->dir, path, resolved)) {
      error = "model.sslrl is a link out of the run directory: refused";
      return nullptr;
    }
    std::lock_guard lock(model_mutex);
    if (!model || time != model_time || size != model_size) {
      try {
        model = std::make_shared<const rl::LoadedModel>(rl::load_model(resolved, options.run->experiment.mlp_shapes));
        model_version = fmt::format("{}:{}", time.time_since_epoch().count(), size);
        model_time = time;
        model_size = size;
      } catch (const std::exception& e) {
        error = e.what();
        return nullptr;
      }
    }
    if (version) *version = model_version;
    return model;
  }

  void routes();
  void run_routes();
  void record_routes();
};

void ViewerServer::Impl::routes() {
  server.set_payload_max_length(options.max_body);
  // What the Keep-Alive response header announces; GuardedServer closes a kept-alive
  // connection after 2 s without a request, or after 100 requests.
  server.set_keep_alive_max_count(static_cast<std::size_t>(server.limits().max_requests_per_connection));
  server.set_keep_alive_timeout(std::chrono::duration_cast<std::chrono::seconds>(server.limits().idle_timeout).count());

  // Checked before routing, and before a body is read:
  //   Host must name this server (DNS rebinding: a page of another name resolving to us);
  //   state changes (POST) need a JSON body, so a cross-site form or a text/plain fetch cannot
  //   send one without a CORS preflight that this server never grants, and from a browser
  //   this server's own Origin;
  //   nothing outside what this server was given: ".." anywhere in the path (raw or decoded).
  server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    const auto refuse = [&](int status, std::string_view why) {
      send_error(res, status, why);
      res.set_header("Connection", "close");
      GuardedServer::close_after_response();  // the body, if any, is never read
      return httplib::Server::HandlerResponse::Handled;
    };
    if (!req.has_header("Host") || !hosts.allows(req.get_header_value("Host"))) {
      return refuse(403, "the Host header does not name this server");
    }
    if (req.target.find("..") != std::string::npos || req.path.find("..") != std::string::npos ||
        req.target.find("%2e%2e") != std::string::npos || req.target.find("%2E%2E") != std::string::npos) {
      return refuse(400, "path refused");
    }
    if (req.method != "GET" && req.method != "HEAD") {
      const std::string type = lower(req.get_header_value("Content-Type"));
      const std::string media = type.substr(0, type.find(';'));
      const auto first = media.find_first_not_of(" \t");
      const auto last = media.find_last_not_of(" \t");
      if (first == std::string::npos || media.substr(first, last - first + 1) != "application/json") {
        return refuse(415, "a request that changes something needs Content-Type: application/json");
      }
      if (req.has_header("Origin") &&
          lower(req.get_header_value("Origin")) != "http://" + lower(req.get_header_value("Host"))) {
        return refuse(403, "cross-origin request refused");
      }
      if (req.has_header("Sec-Fetch-Site")) {
        const std::string site = lower(req.get_header_value("Sec-Fetch-Site"));
        if (site != "same-origin" && site != "none") return refuse(403, "cross-site request refused");
      }
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty()) {
      const char* what = res.status == 404   ? "not found"
                         : res.status == 413 ? "request body too large"
                         : res.status == 414 ? "request URI too long"
                         : res.status == 405 ? "method not allowed"
                         : res.status == 408 ? "request timeout"
                                             : "bad request";
      res.set_content(json{{"error", what}}.dump(), "application/json");
    }
  });
  server.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "internal error";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    send_error(res, 500, what);
  });

  server.Get("/", [](const httplib::Request&, httplib::Response& res) {
    const Asset* a = find_asset("/index.html");
    res.set_content(std::string(a->body), std::string(a->content_type).c_str());
  });
  server.Get(R"(/([a-z_]+\.(?:js|css|html)))", [](const httplib::Request& req, httplib::Response& res) {
    const Asset* a = find_asset(req.path);
    if (!a) return send_error(res, 404, "not found");
    res.set_content(std::string(a->body), std::string(a->content_type).c_str());
  });

  // The live simulation.
  server.Get("/api/catalog", [this](const httplib::Request&, httplib::Response& res) {
    json c = live.catalog();
    c["run"] = options.run.has_value();
    if (options.run) c["run_field"] = field_to_json(sim::make_model(options.run->experiment.task.model));
    c["records"] = options.records.has_value();
    send_json(res, c);
  });
  server.Get("/api/live/status", [this](const httplib::Request&, httplib::Response& res) {
    send_json(res, live.status());
  });
  auto post_json = [this](auto apply) {
    return [this, apply](const httplib::Request& req, httplib::Response& res) {
      json body;
      try {
        body = json::parse(req.body);
      } catch (const json::exception&) {
        return send_error(res, 400, "the body is not JSON");
      }
      if (const std::string e = apply(body); !e.empty()) return send_error(res, 400, e);
      send_json(res, live.status());
    };
  };
  server.Post("/api/live/control", post_json([this](const json& b) { return live.control(b); }));
  server.Post("/api/live/place", post_json([this](const json& b) { return live.place(b); }));
  server.Get("/api/live/stream", [this](const httplib::Request&, httplib::Response& res) {
    auto client = hub.subscribe();
    if (!client) return send_error(res, 503, "too many live clients");
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    FrameHub* h = &hub;
    res.set_chunked_content_provider(
        "text/event-stream",
        [client](std::size_t, httplib::DataSink& sink) {
          const FrameHub::Message m = client->pop(std::chrono::milliseconds(500));
          if (client->closed()) return false;
          if (!m) {
            static constexpr std::string_view kKeepAlive = ": keep-alive\n\n";
            return sink.write(kKeepAlive.data(), kKeepAlive.size());
          }
          std::string event;
          event.reserve(m->size() + 8);
          event.append("data: ").append(*m).append("\n\n");
          return sink.write(event.data(), event.size());
        },
        [h, client](bool) { h->unsubscribe(client); });
  });

  if (options.run) run_routes();
  if (options.records) record_routes();
}

void ViewerServer::Impl::run_routes() {
  server.Get("/api/run", [this](const httplib::Request&, httplib::Response& res) {
    json j = {{"dir", options.run->dir.filename().string()}, {"experiment", options.run->experiment.name}};
    std::string error;
    if (auto m = run_model(error)) {
      j["model"] = {{"episodes", m->info.episodes}, {"samples", m->info.samples},
                    {"algorithm", m->info.algorithm}, {"mlp", m->mlp.shape().describe()}};
    } else {
      j["model"] = nullptr;
      j["model_error"] = error;
    }
    send_json(res, j);
  });
  server.Get("/api/run/metrics", [this](const httplib::Request&, httplib::Response& res) {
    const ServedFile f = read_served_file(options.run->dir, "metrics.csv");
    if (f.status == 404) return send_error(res, 404, "the run has no metrics.csv yet");
    if (f.status != 200) return send_error(res, f.status, "metrics.csv " + f.error);
    send_json(res, metrics_csv_to_json(f.body));
  });
  server.Get("/api/run/eval", [this](const httplib::Request&, httplib::Response& res) {
    const ServedFile f = read_served_file(options.run->dir, "eval.json");
    if (f.status == 404) return send_error(res, 404, "the run has no eval.json yet (written when training ends)");
    if (f.status != 200) return send_error(res, f.status, "eval.json " + f.error);
    try {
      send_json(res, json::parse(f.body));
    } catch (const json::exception&) {
      send_error(res, 500, "eval.json is not valid JSON");
    }
  });
  // V(s) over the field: ?vary=ball|agent&x=&y=&heading=&bx=&by=&nx=&ny=
  server.Get("/api/run/value_map", [this](const httplib::Request& req, httplib::Response& res) {
    auto param = [&](const char* key, double fallback, double& out) {
      if (!req.has_param(key)) {
        out = fallback;
        return true;
      }
      return parse_double(req.get_param_value(key), out);
    };
    double x = 0, y = 0, heading = 0, bx = 0, by = 0, nx = 0, ny = 0;
    if (!param("x", 0.0, x) || !param("y", 0.0, y) || !param("heading", 0.0, heading) ||
        !param("bx", 1.0, bx) || !param("by", 0.0, by) || !param("nx", 61, nx) || !param("ny", 41, ny)) {
      return send_error(res, 400, "x, y, heading, bx, by, nx, ny must be finite numbers");
    }
    const std::string vary = req.has_param("vary") ? req.get_param_value("vary") : "ball";
    if (vary != "ball" && vary != "agent") return send_error(res, 400, "vary must be ball or agent");
    if (nx < 1 || ny < 1 || nx > kMaxValueMapCells || ny > kMaxValueMapCells || nx != std::floor(nx) ||
        ny != std::floor(ny)) {
      return send_error(res, 400, fmt::format("nx and ny must be integers in [1, {}]", kMaxValueMapCells));
    }
    std::string error, version;
    const auto m = run_model(error, &version);
    if (!m) return send_error(res, 404, error);
    const std::string key = fmt::format("{}|{}|{:.17g}|{:.17g}|{:.17g}|{:.17g}|{:.17g}|{}|{}", version, vary, x, y,
                                        heading, bx, by, nx, ny);
    const auto cached = [&](std::string body) {
      res.set_header("X-Cache", "hit");
      res.set_content(std::move(body), "application/json");
    };
    if (auto hit = value_map_cache.find(key)) return cached(std::move(*hit));
    if (!value_map_queue.enter()) {
      res.set_header("Retry-After", "1");
      return send_error(res, 503, "busy: other value maps are being computed; retry");
    }
    struct Leave {
      ValueMapQueue& q;
      ~Leave() { q.leave(); }
    } leave{value_map_queue};
    if (auto hit = value_map_cache.find(key)) return cached(std::move(*hit));  // computed while waiting
    const tasks::ShootTask task(options.run->experiment.task);
    const sim::Model& geo = task.model();
    auto inside = [&](double px, double py, double r) {
      return px >= geo.wall_min.x + r && px <= geo.wall_max.x - r && py >= geo.wall_min.y + r &&
             py <= geo.wall_max.y - r;
    };
    if (!inside(x, y, geo.robot.radius) || !inside(bx, by, geo.ball.radius)) {
      return send_error(res, 400, "the agent and the ball must be inside the field walls");
    }
    // A state of the agent's model as a test episode's start shows it, then moved.
    tasks::ShootPlan base = task.plan(task.view(task.reset(rl::test_episode_seeds(options.run->experiment.test_seed, 1)[0])));
    sim::RobotState& agent = base.world.robots[tasks::ShootTask::kAgent];
    agent.pos = {x, y};
    agent.heading = heading;
    agent.vel = {};
    agent.omega = 0;
    sim::place_ball(geo, base.world, {bx, by});
    tasks::ValueMapSpec spec;
    spec.nx = static_cast<int>(nx);
    spec.ny = static_cast<int>(ny);
    spec.vary = vary == "ball" ? tasks::ValueMapVary::ball : tasks::ValueMapVary::agent;
    const tasks::ValueMap vm = tasks::value_map(task, m->mlp, base, spec);
    json values = json::array();
    double lo = INFINITY, hi = -INFINITY;
    for (const double v : vm.values) {
      if (std::isfinite(v)) {
        values.push_back(std::round(v * 1e5) / 1e5);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      } else {
        values.push_back(nullptr);
      }
    }
    std::string body = json{{"nx", vm.nx}, {"ny", vm.ny}, {"x_min", vm.x_min}, {"x_max", vm.x_max},
                            {"y_min", vm.y_min}, {"y_max", vm.y_max}, {"vary", vary},
                            {"min", std::isfinite(lo) ? json(lo) : json(nullptr)},
                            {"max", std::isfinite(hi) ? json(hi) : json(nullptr)},
                            {"episodes", m->info.episodes}, {"values", std::move(values)}}
                           .dump();
    value_map_cache.put(key, body);
    res.set_header("X-Cache", "miss");
    res.set_content(std::move(body), "application/json");
  });
}

void ViewerServer::Impl::record_routes() {
  server.Get("/api/records", [this](const httplib::Request&, httplib::Response& res) {
    const ServedFile f = read_served_file(*options.records, "index.json");
    if (f.status == 404) return send_error(res, 404, "the records directory has no index.json");
    if (f.status != 200) return send_error(res, f.status, "index.json " + f.error);
    try {
      send_json(res, json::parse(f.body));
    } catch (const json::exception&) {
      send_error(res, 500, "index.json is not valid JSON");
    }
  });
  server.Get(R"(/api/records/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
    const std::string name = req.matches[1];
    if (!is_safe_record_name(name)) return send_error(res, 400, "not a recording file name");
    ServedFile f = read_served_file(*options.records, name);
    if (f.status == 404) return send_error(res, 404, "no such recording");
    if (f.status != 200) return send_error(res, f.status, f.error);
    res.set_content(std::move(f.body), "application/json");
  });
}

ViewerServer::ViewerServer(ServerOptions options, LiveSession& live, FrameHub& hub)
    : impl_(std::make_unique<Impl>(std::move(options), live, hub)) {
  impl_->routes();
}

ViewerServer::~ViewerServer() { stop(); }

int ViewerServer::bind() {
  const ServerOptions& o = impl_->options;
  if (const std::string e = check_bind_host(o.host); !e.empty()) throw std::runtime_error(e);
  const std::string host = o.host == "localhost" ? "127.0.0.1" : o.host;
  int port = o.port;
  if (o.port == 0) {
    port = impl_->server.bind_to_any_port(host);
    if (port <= 0) throw std::runtime_error(fmt::format("cannot bind {} on any port", o.host));
  } else if (!impl_->server.bind_to_port(host, o.port)) {
    throw std::runtime_error(fmt::format("cannot bind {}:{} (in use, or not an address of this machine)", o.host, o.port));
  }
  impl_->server.enlarge_backlog();
  impl_->hosts.configure(o.host, port, o.allowed_hosts);
  return port;
}

bool ViewerServer::listen() {
  impl_->server.start_front();
  return impl_->server.listen_after_bind();
}

void ViewerServer::stop() {
  if (!impl_) return;
  impl_->hub.close();
  impl_->server.stop();
  impl_->server.stop_front();
}

}  // namespace sslrl::web
