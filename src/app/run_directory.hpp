#pragma once
// A training run directory (`sslrl train --out DIR`, `sslrl report`'s runs/<id>) made
// crash-safe, and Ctrl-C during long commands.
//
// The checkpoint (DIR/model.sslrl, written atomically) is the truth: it holds the network,
// the learner's whole state (rl::LearnerState) and the run record below (the metrics rows,
// the training time so far, whether the run is finished). Every other file is derived from
// it and written atomically too, after it: metrics.csv is rewritten whole from the record at
// every evaluation and on --resume, so a crash at any byte leaves either the old or the new
// file, never a cut row, and a resumed run never repeats or glues rows.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/experiment.hpp"
#include "rl/learner.hpp"
#include "rl/mlp.hpp"

namespace sslrl::app {

// A command stopped by SIGINT or SIGTERM after saving what it had; main() prints the message
// (what was kept, how to go on) and exits with 128 + signal: 130 for SIGINT, 143 for SIGTERM.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& message) : std::runtime_error(message), signal_(signal) {}
  int signal() const { return signal_; }
  int exit_code() const { return 128 + signal_; }

 private:
  int signal_;
};

// "SIGINT", "SIGTERM".
std::string signal_name(int signal);

// While an object lives, SIGINT and SIGTERM do not kill the process: the first one is
// recorded (requested()), for the command to stop at its next safe point (after the current
// training round), save and throw Interrupted; a second one ends the process at once with
// 128 + signal, which loses nothing on disk because every file is replaced atomically. Objects
// nest (report runs train): only the outermost installs and restores the handlers.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  static bool requested();
  static int signal_number();  // the first signal received, 0 if none
};

// An exclusive lock on a run directory (flock on DIR/.sslrl.lock, released when the process
// ends, however it ends), so two commands never train into one directory at once. Throws
// InputError naming the directory and the other process.
class RunDirLock {
 public:
  explicit RunDirLock(const std::filesystem::path& dir);
  ~RunDirLock();
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;

 private:
  int fd_ = -1;
};

// Removes the temporary files a killed sslrl left in `dir`: NAME.tmp.PID.N (model files) and
// .NAME.tmp.PID (other outputs), when process PID no longer runs. Returns their names.
std::vector<std::string> remove_stale_temp_files(const std::filesystem::path& dir);

// What a checkpoint records of its run besides the network and the learner state (in the
// model file's extra.run).
struct RunRecord {
  std::vector<std::string> metrics_rows;  // metrics.csv's rows, without the newline
  double seconds = 0.0;                   // training wall time of all sessions so far, s
  double cpu_seconds = 0.0;               // their CPU time (all threads), s
  bool finished = false;                  // trained, evaluated, eval.json written
};
nlohmann::json run_record_json(const RunRecord& r);

// The state --resume continues from.
struct Checkpoint {
  rl::Mlp mlp;
  rl::LearnerState state;
  RunRecord run;
};

// Loads `model_path` for --resume and checks that it is a checkpoint of this run: format
// version 2 with a training state, written for the same experiment and variant with the same
// network shape and learner settings (the episode budget and the thread count may differ),
// and a valid run record (metrics rows of `metrics_columns` numbers, episodes increasing up to
// the checkpoint's). Throws InputError naming the file and the key.
Checkpoint load_checkpoint(const std::filesystem::path& model_path, const ExperimentConfig& x,
                           std::size_t metrics_columns);

// Writes metrics.csv whole (header line, then the rows), atomically.
void write_metrics_file(const std::filesystem::path& path, const std::string& header,
                        const std::vector<std::string>& rows);

}  // namespace sslrl::app
