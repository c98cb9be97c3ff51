#pragma once
// Versioned model files for rl::Mlp. Byte layout (all integers little-endian):
//
//   offset      size  content
//   0           8     magic "SSLRLMLP"
//   8           4     uint32 format version (kModelFormatVersion)
//   12          4     uint32 H, length of the JSON header
//   16          H     JSON header, UTF-8 (layer sizes, activations, c, feature scaling,
//                     names, algorithm, training config, episodes, samples, extra)
//   16+H        8     uint64 P, number of parameters
//   24+H        8P    parameters as IEEE-754 binary64, little-endian, in Mlp's flat order
//                     (layer by layer: W_l row-major, then b_l)
//   24+H+8P     8     uint64 FNV-1a 64 checksum of bytes [0, 24+H+8P)
//
// FNV-1a detects every single-byte change (each step is a bijection of the hash state) and
// most others; it guards against truncation and disk or transfer corruption, not tampering.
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

#include "rl/mlp.hpp"

namespace sslrl::rl {

inline constexpr std::uint32_t kModelFormatVersion = 1;
inline constexpr std::string_view kModelMagic = "SSLRLMLP";

// What a model file says besides the network.
struct ModelInfo {
  std::vector<std::string> feature_names;  // empty or one per input
  std::vector<std::string> output_names;   // empty or one per output (e.g. action names)
  std::string algorithm;                   // "td_value_iteration", "q_learning", ...
  nlohmann::json training_config;          // e.g. to_json(LearnerConfig) or the task config
  std::int64_t episodes = 0;               // training episodes behind these weights
  std::int64_t samples = 0;                // training samples collected
  nlohmann::json extra;                    // anything else (task name, git revision, ...)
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

// In-memory form, for files and for sending networks between processes. Throws
// std::invalid_argument if the network is empty or not finite, or names do not fit.
std::vector<std::byte> encode_model(const Mlp& mlp, const ModelInfo& info = {});
// `source` names the bytes in error messages (a path, "rank 3", ...). With `expected`, a
// network of another shape (sizes, activations or c) is rejected.
LoadedModel decode_model(std::span<const std::byte> bytes, std::string_view source,
                         const std::optional<MlpShape>& expected = std::nullopt);

// Atomic write: `path` is either the old file or the complete new one, never a mix.
void save_model(const std::filesystem::path& path, const Mlp& mlp, const ModelInfo& info = {});
LoadedModel load_model(const std::filesystem::path& path,
                       const std::optional<MlpShape>& expected = std::nullopt);

// The weights as readable markdown, like the thesis' Appendix B: one table per layer, one
// row per neuron, one column per input of the layer plus the bias. First-layer columns use
// the feature names when given (inputs are after feature scaling); output rows use the
// output names.
std::string weights_markdown(const Mlp& mlp, const ModelInfo& info = {});

}  // namespace sslrl::rl
