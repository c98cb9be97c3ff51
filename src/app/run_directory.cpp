#include "app/run_directory.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <mutex>

#include "app/atomic_file.hpp"
#include "app/scene.hpp"
#include "rl/model_file.hpp"

namespace sslrl::app {

namespace fs = std::filesystem;

// ---- signals ----

namespace {

std::atomic<int> g_stop_signal{0};
std::mutex g_install_mutex;
int g_install_depth = 0;
struct sigaction g_old_int {};
struct sigaction g_old_term {};

void write_stderr(const char* text) {
  const std::size_t n = std::strlen(text);
  [[maybe_unused]] const ssize_t w = ::write(STDERR_FILENO, text, n);
}

// Only async-signal-safe calls: an atomic exchange, write(2), _exit(2).
void on_train_stop_signal(int sig) {
  int none = 0;
  if (g_stop_signal.compare_exchange_strong(none, sig)) {
    write_stderr(sig == SIGINT ? "\nsslrl: SIGINT: stopping after the current training round to save a "
                                 "checkpoint (press Ctrl-C again to stop at once)\n"
                               : "\nsslrl: SIGTERM: stopping after the current training round to save a "
                                 "checkpoint\n");
    return;
  }
  write_stderr("\nsslrl: second signal: stopping at once; the last checkpoint is kept\n");
  ::_exit(128 + sig);
}

}  // namespace

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return fmt::format("signal {}", signal);
  }
}

StopSignals::StopSignals() {
  const std::lock_guard lock(g_install_mutex);
  if (g_install_depth++ > 0) return;
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_train_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // reads and writes in progress go on; the flag is polled
  ::sigaction(SIGINT, &sa, &g_old_int);
  ::sigaction(SIGTERM, &sa, &g_old_term);
}

StopSignals::~StopSignals() {
  const std::lock_guard lock(g_install_mutex);
  if (--g_install_depth > 0) return;
  ::sigaction(SIGINT, &g_old_int, nullptr);
  ::sigaction(SIGTERM, &g_old_term, nullptr);
  g_stop_signal = 0;
}

bool StopSignals::requested() { return g_stop_signal.load() != 0; }
int StopSignals::signal_number() { return g_stop_signal.load(); }

// ---- the directory lock ----

RunDirLock::RunDirLock(const fs::path& dir) {
  const fs::path path = dir / ".sslrl.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw InputError(fmt::format("--out: cannot create the lock file {}: {}", path.string(),
                                 std::strerror(errno)));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    throw InputError(fmt::format("--out: {} is in use by another sslrl process{}; wait for it to end "
                                 "or choose another directory",
                                 dir.string(), n > 0 ? fmt::format(" (pid {})", std::string(buf, static_cast<std::size_t>(n))) : ""));
  }
  const std::string pid = std::to_string(static_cast<long>(::getpid()));
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t w = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

RunDirLock::~RunDirLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

// ---- stale temporary files ----

namespace {

bool all_digits(std::string_view s, std::size_t max_digits) {
  return !s.empty() && s.size() <= max_digits &&
         std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The process id in a temporary file's name, or 0 if it is not one of ours:
// rl::save_model writes NAME.tmp.PID.N, AtomicFile .NAME.tmp.PID. (No std::regex: GCC 12
// warns inside it under the sanitizer flags.)
long temp_file_pid(std::string_view name) {
  const std::size_t at = name.rfind(".tmp.");
  if (at == std::string_view::npos || at == 0) return 0;
  const std::string_view tail = name.substr(at + 5);
  const std::size_t dot = tail.find('.');
  std::string_view pid;
  if (dot != std::string_view::npos) {
    if (!all_digits(tail.substr(dot + 1), 10)) return 0;
    pid = tail.substr(0, dot);
  } else {
    if (name.front() != '.' || at < 2) return 0;
    pid = tail;
  }
  if (!all_digits(pid, 9)) return 0;
  return std::stol(std::string(pid));
}

}  // namespace

std::vector<std::string> remove_stale_temp_files(const fs::path& dir) {
  std::vector<std::string> removed;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file(ec)) continue;
    const std::string name = e.path().filename().string();
    const long pid = temp_file_pid(name);
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    // kill(pid, 0) fails with ESRCH only if no such process exists (EPERM: it runs, as
    // another user).
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    if (fs::remove(e.path(), ec)) removed.push_back(name);
  }
  return removed;
}

// ---- the run record ----

nlohmann::json run_record_json(const RunRecord& r) {
  return {{"metrics", r.metrics_rows}, {"seconds", r.seconds}, {"cpu_seconds", r.cpu_seconds}, {"finished", r.finished}};
}

namespace {

std::string shown(const nlohmann::json& v) {
  std::string text = v.dump();
  return text.size() > 40 ? text.substr(0, 37) + "..." : text;
}

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t p = 0;
  while (true) {
    const std::size_t comma = line.find(',', p);
    cells.push_back(line.substr(p, comma == std::string_view::npos ? std::string_view::npos : comma - p));
    if (comma == std::string_view::npos) break;
    p = comma + 1;
  }
  return cells;
}

// The first key whose value differs between two objects, as "a.b", or "" if they are equal.
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b, const std::string& prefix = "") {
  if (a.is_object() && b.is_object()) {
    for (const auto& [key, value] : a.items()) {
      const auto it = b.find(key);
      if (it == b.end()) return prefix + key;
      if (std::string d = first_difference(value, *it, prefix + key + "."); !d.empty()) return d;
    }
    for (const auto& [key, value] : b.items()) {
      if (!a.contains(key)) return prefix + key;
    }
    return {};
  }
  if (a != b) return prefix.empty() ? std::string("(all)") : prefix.substr(0, prefix.size() - 1);
  return {};
}

[[noreturn]] void refuse(const std::string& file, const std::string& key, const std::string& what) {
  throw InputError(fmt::format("--resume: {}: {}: {}", file, key, what));
}

const nlohmann::json* at_path(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* v = &j;
  std::size_t p = 0;
  while (v && p <= dotted.size()) {
    const std::size_t dot = dotted.find('.', p);
    const std::string key = dotted.substr(p, dot == std::string::npos ? std::string::npos : dot - p);
    v = v->is_object() && v->contains(key) ? &(*v)[key] : nullptr;
    if (dot == std::string::npos) break;
    p = dot + 1;
  }
  return v;
}

}  // namespace

Checkpoint load_checkpoint(const fs::path& model_path, const ExperimentConfig& x,
                           std::size_t metrics_columns) {
  const std::string file = model_path.string();
  const auto bad = [&](const std::string& key, const std::string& what) { refuse(file, key, what); };
  rl::LoadedModel m;
  try {
    m = rl::load_model(model_path, x.mlp);
  } catch (const rl::ModelFileError& e) {
    throw InputError(fmt::format("--resume: {}", e.what()));
  }
  if (!m.info.training_state) {
    bad("training_state",
        "missing: the file is a plain model (format version 1, not written by sslrl train, or kept "
        "after training diverged), not a checkpoint, so the run cannot continue exactly; train "
        "afresh (without --resume) or into another --out");
  }
  if (m.info.algorithm != x.algorithm) {
    bad("algorithm", fmt::format("'{}', but this run's learner is '{}': --resume continues only the same learner",
                                 m.info.algorithm, x.algorithm));
  }
  const nlohmann::json& extra = m.info.extra;
  if (!extra.is_object()) bad("extra", "must be an object with experiment, variant and run");
  const auto string_key = [&](const char* key) {
    const auto it = extra.find(key);
    if (it == extra.end() || !it->is_string() || it->get_ref<const std::string&>().size() > 4096) {
      bad(fmt::format("extra.{}", key), fmt::format("{}: must be a string of at most 4096 characters",
                                                   it == extra.end() ? std::string("missing") : shown(*it)));
    }
    return it->get<std::string>();
  };
  if (const std::string e = string_key("experiment"); e != x.name) {
    bad("extra.experiment", fmt::format("'{}', but this run is '{}': --resume continues only the same "
                                        "experiment; train afresh or into another --out",
                                        e, x.name));
  }
  if (const std::string v = string_key("variant"); v != x.variant) {
    bad("extra.variant", fmt::format("'{}', but this run's --variant is '{}'", v, x.variant));
  }
  if (const std::string w = string_key("world"); w != x.world) {
    bad("extra.world", fmt::format("'{}', but this run's --world is '{}': --resume continues only in the "
                                   "same world",
                                   w, x.world));
  }

  rl::LearnerConfig saved;
  try {
    if (!m.info.training_config.is_object()) throw std::invalid_argument("must be an object");
    from_json(m.info.training_config, saved);
    saved.validate();
  } catch (const std::exception& e) {
    bad("training_config", e.what());
  }
  nlohmann::json a = saved, b = x.learner;
  for (const char* key : {"max_episodes", "threads"}) {
    a.erase(key);
    b.erase(key);
  }
  if (const std::string key = first_difference(a, b); !key.empty()) {
    const nlohmann::json* va = at_path(a, key);
    const nlohmann::json* vb = at_path(b, key);
    bad(fmt::format("training_config.{}", key),
        fmt::format("{} in the checkpoint, {} in this run: --resume continues only the same learning "
                    "settings (the episode budget and --threads may change); give the same config "
                    "and --seed, or train afresh",
                    va ? shown(*va) : "missing", vb ? shown(*vb) : "missing"));
  }

  Checkpoint c;
  c.mlp = std::move(m.mlp);
  c.state = std::move(*m.info.training_state);
  if (c.state.replay.capacity != x.learner.replay_window) {
    bad("training_state.replay.capacity",
        fmt::format("{}, but the config's replay_window is {}", c.state.replay.capacity, x.learner.replay_window));
  }
  const auto run_it = extra.find("run");
  if (run_it == extra.end() || !run_it->is_object()) bad("extra.run", "missing or not an object");
  const nlohmann::json& run = *run_it;
  for (const auto& [key, value] : run.items()) {
    if (key != "metrics" && key != "seconds" && key != "cpu_seconds" && key != "finished") {
      bad(fmt::format("extra.run.{}", key.size() > 40 ? key.substr(0, 40) : key), "is not known to this build");
    }
  }
  const auto seconds = run.find("seconds");
  if (seconds == run.end() || !seconds->is_number() || !(seconds->get<double>() >= 0.0) ||
      !(seconds->get<double>() <= 1e9)) {
    bad("extra.run.seconds", fmt::format("{}: must be a number of seconds in [0, 1e9]",
                                         seconds == run.end() ? std::string("missing") : shown(*seconds)));
  }
  c.run.seconds = seconds->get<double>();
  // Written since the report measures the learners' cost; older checkpoints have none (0).
  if (const auto cpu = run.find("cpu_seconds"); cpu != run.end()) {
    if (!cpu->is_number() || !(cpu->get<double>() >= 0.0) || !(cpu->get<double>() <= 1e9)) {
      bad("extra.run.cpu_seconds", fmt::format("{}: must be a number of seconds in [0, 1e9]", shown(*cpu)));
    }
    c.run.cpu_seconds = cpu->get<double>();
  }
  const auto finished = run.find("finished");
  if (finished == run.end() || !finished->is_boolean()) {
    bad("extra.run.finished", fmt::format("{}: must be true or false",
                                          finished == run.end() ? std::string("missing") : shown(*finished)));
  }
  c.run.finished = finished->get<bool>();
  const auto metrics = run.find("metrics");
  if (metrics == run.end() || !metrics->is_array() || metrics->size() > 1000000) {
    bad("extra.run.metrics", "must be an array of at most 1000000 metrics.csv rows");
  }
  double last_episodes = 0.0;
  for (std::size_t i = 0; i < metrics->size(); ++i) {
    const nlohmann::json& row = (*metrics)[i];
    const std::string key = fmt::format("extra.run.metrics[{}]", i);
    if (!row.is_string() || row.get_ref<const std::string&>().size() > 1024) {
      bad(key, fmt::format("{}: must be a string of at most 1024 characters", shown(row)));
    }
    const std::string& text = row.get_ref<const std::string&>();
    const auto cells = split_commas(text);
    if (cells.size() != metrics_columns) {
      bad(key, fmt::format("has {} fields; metrics.csv has {} columns", cells.size(), metrics_columns));
    }
    for (std::size_t k = 0; k < cells.size(); ++k) {
      double v = 0.0;
      const auto [end, ec] = std::from_chars(cells[k].data(), cells[k].data() + cells[k].size(), v);
      const bool loss = k + 1 == cells.size();
      if (cells[k].empty() || ec != std::errc() || end != cells[k].data() + cells[k].size() ||
          (!std::isfinite(v) && !(loss && std::isnan(v))) || v < 0.0) {
        bad(key, fmt::format("field {} '{}' is not a number >= 0", k + 1, cells[k]));
      }
      if (k == 0 && (v != std::floor(v) || v <= last_episodes || v > static_cast<double>(c.state.episodes))) {
        bad(key, fmt::format("episodes {} must be an integer above the previous row's ({}) and at most the "
                             "checkpoint's {}",
                             cells[k], last_episodes, c.state.episodes));
      }
      if (k == 0) last_episodes = v;
    }
    c.run.metrics_rows.push_back(text);
  }
  return c;
}

void write_metrics_file(const fs::path& path, const std::string& header, const std::vector<std::string>& rows) {
  AtomicFile f(path);
  f.stream() << header << '\n';
  for (const std::string& row : rows) f.stream() << row << '\n';
  f.commit();
}

}  // namespace sslrl::app
