#pragma once
// Versioned model files for rl::Mlp, optionally with the learner's training state (a
// checkpoint). Byte layout of format version 2 (all integers little-endian):
//
//   offset          size  content
//   0               8     magic "SSLRLMLP"
//   8               4     uint32 format version (kModelFormatVersion)
//   12              4     uint32 H, length of the JSON header
//   16              H     JSON header, UTF-8 (layer sizes, activations, c, feature scaling,
//                         names, algorithm, training config, episodes, samples, extra, and
//                         for a checkpoint "training_state": counters, loss, eta, the replay
//                         window's size and position, the last statistics)
//   16+H            8     uint64 P, number of parameters
//   24+H            8P    parameters as IEEE-754 binary64, little-endian, in Mlp's flat order
//                         (layer by layer: W_l row-major, then b_l)
//   24+H+8P         8     uint64 S, number of training-state values (0 without a state)
//   32+H+8P         8S    training-state values as binary64: the replay window's inputs,
//                         targets and (masked windows only) mask, row by row in storage order,
//                         then the momentum velocity (P values) if the header says so
//   32+H+8P+8S      8     uint64 FNV-1a 64 checksum of everything before it
//
// Version 1 files (no S field and no training state) are still read: they are plain models,
// which `sslrl eval` and `serve` use and `train --resume` refuses (it needs the state).
//
// FNV-1a detects every single-byte change (each step is a bijection of the hash state) and
// most others; it guards against truncation and disk or transfer corruption, not tampering.
// So every header field is also range-checked on reading: a hand-edited header with a valid
// checksum is refused with a ModelFileError naming the key and the allowed range.
// Files are written atomically: a temporary file in the same directory, fsync, rename.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rl/learner.hpp"
#include "rl/mlp.hpp"

namespace sslrl::rl {

inline constexpr std::uint32_t kModelFormatVersion = 2;
inline constexpr std::uint32_t kOldestModelFormatVersion = 1;
inline constexpr std::string_view kModelMagic = "SSLRLMLP";

// Bounds on what a model file may declare (checked on reading; the writer never exceeds them).
inline constexpr std::size_t kMaxModelFileBytes = std::size_t{2} << 30;  // 2 GiB
inline constexpr int kMaxLayerSize = 4096;          // inputs, neurons or outputs of a layer
inline constexpr int kMaxHiddenLayers = 8;
inline constexpr std::int64_t kMaxModelEpisodes = 100000000;  // as `train --episodes`
inline constexpr std::int64_t kMaxModelSamples = std::int64_t{1} << 53;
inline constexpr int kMaxReplayWindow = 10000000;   // as [learning] replay_window

// What a model file says besides the network.
struct ModelInfo {
  std::vector<std::string> feature_names;  // empty or one per input
  std::vector<std::string> output_names;   // empty or one per output (e.g. action names)
  std::string algorithm;                   // "td_value_iteration", "q_learning", ...
  nlohmann::json training_config;          // e.g. to_json(LearnerConfig) or the task config
  std::int64_t episodes = 0;               // training episodes behind these weights
  std::int64_t samples = 0;                // training samples collected
  nlohmann::json extra;                    // anything else (task name, git revision, ...)
  // A checkpoint's learner state (Learner::export_state()); its episodes and samples equal
  // the two fields above. Format version 2 only.
  std::optional<LearnerState> training_state;
};

struct LoadedModel {
  Mlp mlp;
  ModelInfo info;
};

// Errors name the file (or the in-memory source) and what is wrong with it.
class ModelFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::uint64_t fnv1a64(std::span<const std::byte> bytes);

// A hash of what a run produced: the network's parameters and feature scaling, and the
// training state if there is one (counters, replay window, velocity). Two runs that hash the
// same continue identically. Wall-clock fields (metrics, seconds) are not in it.
std::uint64_t model_hash(const Mlp& mlp, const std::optional<LearnerState>& state = std::nullopt);

// In-memory form, for files and for sending networks between processes. Throws
// std::invalid_argument if the network is empty or not finite, or names do not fit.
std::vector<std::byte> encode_model(const Mlp& mlp, const ModelInfo& info = {});
// `source` names the bytes in error messages (a path, "rank 3", ...). With `expected`, a
// network of another shape (sizes, activations or c) is rejected.
LoadedModel decode_model(std::span<const std::byte> bytes, std::string_view source,
                         const std::optional<MlpShape>& expected = std::nullopt);

// Atomic write: `path` is either the old file or the complete new one, never a mix. The
// temporary file is PATH.tmp.PID.N; one left by a killed process is removed by the next run
// (app/run_directory.hpp).
void save_model(const std::filesystem::path& path, const Mlp& mlp, const ModelInfo& info = {});
// Reads at most kMaxModelFileBytes of a regular file (a FIFO or device is refused unread).
LoadedModel load_model(const std::filesystem::path& path,
                       const std::optional<MlpShape>& expected = std::nullopt);
// The same, accepting a network of any one of `accepted` shapes (a value function or Q(s, .)
// of one task, say).
LoadedModel load_model(const std::filesystem::path& path, std::span<const MlpShape> accepted);

// The weights as readable markdown, like the thesis' Appendix B: one table per layer, one
// row per neuron, one column per input of the layer plus the bias. First-layer columns use
// the feature names when given (inputs are after feature scaling); output rows use the
// output names.
std::string weights_markdown(const Mlp& mlp, const ModelInfo& info = {});

}  // namespace sslrl::rl
