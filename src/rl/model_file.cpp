#include "rl/model_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <limits>
#include <system_error>

#include "common/bounded_read.hpp"

namespace sslrl::rl {

namespace {

constexpr std::size_t kPrefixBytes = 16;  // magic, version, header length
constexpr std::size_t kMinFileBytes = kPrefixBytes + 8 + 8;  // + parameter count, checksum

void put_u32(std::vector<std::byte>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xFFu));
}
void put_u64(std::vector<std::byte>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xFFu));
}
void put_doubles(std::vector<std::byte>& out, const double* p, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) put_u64(out, std::bit_cast<std::uint64_t>(p[k]));
}
std::uint32_t get_u32(std::span<const std::byte> b, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= std::to_integer<std::uint32_t>(b[at + i]) << (8 * i);
  return v;
}
std::uint64_t get_u64(std::span<const std::byte> b, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8; ++i) v |= std::to_integer<std::uint64_t>(b[at + i]) << (8 * i);
  return v;
}
double get_double(std::span<const std::byte> b, std::size_t at) {
  return std::bit_cast<double>(get_u64(b, at));
}

[[noreturn]] void fail(std::string_view source, std::string_view what) {
  throw ModelFileError(fmt::format("model file '{}': {}", source, what));
}

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
}

void check_names(const std::vector<std::string>& names, int n, std::string_view what) {
  if (!names.empty() && static_cast<int>(names.size()) != n) {
    throw std::invalid_argument(
        fmt::format("model info: {} {} for a network with {}", names.size(), what, n));
  }
}

// The header's keys, read with their type and range checked: a hostile value (1e300 where
// an episode count belongs, -5, a string, a 10^9-element array) is refused with one line
// naming the key and what is allowed, before anything is allocated from it.
class Fields {
 public:
  Fields(const nlohmann::json& j, std::string_view source, std::string prefix)
      : j_(j), source_(source), prefix_(std::move(prefix)) {
    if (!j_.is_object()) fail(source_, fmt::format("header {}: expected an object", where()));
  }

  [[noreturn]] void bad(std::string_view key, std::string_view what) const {
    const nlohmann::json* v = find(key);
    std::string text = v ? v->dump() : std::string("missing");
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    fail(source_, fmt::format("header key '{}{}' = {}: {}", prefix_, key, text, what));
  }
  const nlohmann::json* find(std::string_view key) const {
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  const nlohmann::json& at(std::string_view key) const {
    const nlohmann::json* v = find(key);
    if (!v) fail(source_, fmt::format("header key '{}{}' is missing", prefix_, key));
    return *v;
  }
  void only(std::initializer_list<std::string_view> known) const {
    for (const auto& [key, value] : j_.items()) {
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        std::string text = key.size() > 40 ? key.substr(0, 37) + "..." : key;
        fail(source_, fmt::format("header key '{}{}' is not known to this build", prefix_, text));
      }
    }
  }
  std::int64_t integer(std::string_view key, std::int64_t lo, std::int64_t hi,
                       std::optional<std::int64_t> fallback = std::nullopt) const {
    const nlohmann::json* v = find(key);
    if (!v && fallback) return *fallback;
    const std::string allowed = fmt::format("must be an integer in [{}, {}]", lo, hi);
    if (!v || !v->is_number_integer()) bad(key, allowed);
    if (v->is_number_unsigned()) {
      const auto u = v->get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(hi) || (lo > 0 && u < static_cast<std::uint64_t>(lo))) {
        bad(key, allowed);
      }
      return static_cast<std::int64_t>(u);
    }
    const auto i = v->get<std::int64_t>();
    if (i < lo || i > hi) bad(key, allowed);
    return i;
  }
  // A finite number in [lo, hi]; with allow_null, null reads as NaN (a loss not yet known).
  double number(std::string_view key, double lo, double hi, bool allow_null = false) const {
    const nlohmann::json& v = at(key);
    if (allow_null && v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    const double x = v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
    if (!(x >= lo && x <= hi)) {
      bad(key, fmt::format("must be a finite number in [{}, {}]{}", lo, hi,
                           allow_null ? " or null" : ""));
    }
    return x;
  }
  std::string string(std::string_view key, std::size_t max_size, std::string fallback = {}) const {
    const nlohmann::json* v = find(key);
    if (!v) return fallback;
    if (!v->is_string() || v->get_ref<const std::string&>().size() > max_size) {
      bad(key, fmt::format("must be a string of at most {} characters", max_size));
    }
    return v->get<std::string>();
  }
  bool boolean(std::string_view key) const {
    const nlohmann::json& v = at(key);
    if (!v.is_boolean()) bad(key, "must be true or false");
    return v.get<bool>();
  }
  // An array of exactly n elements (any n in [lo, hi] when n < 0).
  const nlohmann::json& array(std::string_view key, long n, std::size_t lo = 0,
                              std::size_t hi = 0) const {
    const nlohmann::json& v = at(key);
    if (n >= 0) {
      if (!v.is_array() || v.size() != static_cast<std::size_t>(n)) {
        bad(key, fmt::format("must be an array of {} elements", n));
      }
    } else if (!v.is_array() || v.size() < lo || v.size() > hi) {
      bad(key, fmt::format("must be an array of {} to {} elements", lo, hi));
    }
    return v;
  }
  std::vector<double> finite_numbers(std::string_view key, long n) const {
    const nlohmann::json& a = array(key, n);
    std::vector<double> out;
    out.reserve(a.size());
    for (const nlohmann::json& e : a) {
      if (!e.is_number() || !std::isfinite(e.get<double>())) {
        bad(key, fmt::format("must be an array of {} finite numbers", n));
      }
      out.push_back(e.get<double>());
    }
    return out;
  }
  // Names: empty, or one string (at most 128 characters) per input or output.
  std::vector<std::string> names(std::string_view key, int n) const {
    const nlohmann::json* v = find(key);
    if (!v) return {};
    if (!v->is_array() || (!v->empty() && v->size() != static_cast<std::size_t>(n))) {
      bad(key, fmt::format("must be an empty array or one of {} names", n));
    }
    std::vector<std::string> out;
    for (const nlohmann::json& e : *v) {
      if (!e.is_string() || e.get_ref<const std::string&>().size() > 128) {
        bad(key, "names must be strings of at most 128 characters");
      }
      out.push_back(e.get<std::string>());
    }
    return out;
  }
  Fields object(std::string_view key) const {
    const nlohmann::json& v = at(key);
    if (!v.is_object()) bad(key, "must be an object");
    return Fields(v, source_, fmt::format("{}{}.", prefix_, key));
  }
  std::string where() const { return prefix_.empty() ? std::string("(top level)") : prefix_; }

 private:
  const nlohmann::json& j_;
  std::string_view source_;
  std::string prefix_;
};

// Training-state values in the file: the replay rows, then the velocity.
std::size_t state_values(int rows, const MlpShape& shape, bool masked, bool velocity) {
  const auto r = static_cast<std::size_t>(rows);
  return r * static_cast<std::size_t>(shape.inputs) +
         r * static_cast<std::size_t>(shape.outputs) * (masked ? 2u : 1u) +
         (velocity ? shape.num_parameters() : 0u);
}

nlohmann::json stats_json(const EpisodeStats& s) {
  nlohmann::json outcomes = nlohmann::json::object();
  for (const auto& [code, n] : s.outcomes) outcomes[std::to_string(code)] = n;
  return {{"after_episodes", s.after_episodes}, {"episodes", s.episodes},
          {"outcomes", outcomes},               {"sum_return", s.sum_return},
          {"sum_steps", s.sum_steps},           {"sum_success_steps", s.sum_success_steps}};
}

EpisodeStats read_stats(const Fields& f) {
  f.only({"after_episodes", "episodes", "outcomes", "sum_return", "sum_steps", "sum_success_steps"});
  EpisodeStats s;
  s.after_episodes = f.integer("after_episodes", 0, kMaxModelEpisodes);
  s.episodes = static_cast<int>(f.integer("episodes", 0, 10000000));
  const Fields o = f.object("outcomes");
  std::int64_t total = 0;
  const nlohmann::json& outcomes = f.at("outcomes");
  if (outcomes.size() > 64) f.bad("outcomes", "must hold at most 64 outcome codes");
  for (const auto& [key, value] : outcomes.items()) {
    int code = 0;
    const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), code);
    if (ec != std::errc() || end != key.data() + key.size() || code < -64 || code > 64) {
      f.bad("outcomes", "keys must be outcome codes, integers in [-64, 64]");
    }
    const std::int64_t n = o.integer(key, 0, s.episodes);
    total += n;
    s.outcomes[code] = static_cast<int>(n);
  }
  if (total != s.episodes) f.bad("outcomes", fmt::format("counts must add up to episodes ({})", s.episodes));
  s.sum_return = f.number("sum_return", -1e300, 1e300);
  s.sum_steps = f.integer("sum_steps", 0, kMaxModelSamples);
  s.sum_success_steps = f.integer("sum_success_steps", 0, s.sum_steps);
  return s;
}

}  // namespace

std::uint64_t fnv1a64(std::span<const std::byte> bytes) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (const std::byte b : bytes) {
    h ^= std::to_integer<std::uint64_t>(b);
    h *= 0x100000001B3ULL;
  }
  return h;
}

std::uint64_t model_hash(const Mlp& mlp, const std::optional<LearnerState>& state) {
  std::vector<std::byte> bytes;
  const std::vector<double> params = mlp.parameters();
  put_doubles(bytes, params.data(), params.size());
  put_doubles(bytes, mlp.scaling().offset.data(), static_cast<std::size_t>(mlp.scaling().offset.size()));
  put_doubles(bytes, mlp.scaling().scale.data(), static_cast<std::size_t>(mlp.scaling().scale.size()));
  if (state) {
    for (const std::int64_t v : {state->episodes, state->rounds, state->samples, state->replay.total,
                                 static_cast<std::int64_t>(state->replay.next),
                                 static_cast<std::int64_t>(state->replay.inputs.rows())}) {
      put_u64(bytes, static_cast<std::uint64_t>(v));
    }
    const ReplayBuffer::Snapshot& r = state->replay;
    put_doubles(bytes, r.inputs.data(), static_cast<std::size_t>(r.inputs.size()));
    put_doubles(bytes, r.targets.data(), static_cast<std::size_t>(r.targets.size()));
    put_doubles(bytes, r.mask.data(), static_cast<std::size_t>(r.mask.size()));
    put_doubles(bytes, state->velocity.data(), state->velocity.size());
  }
  return fnv1a64(bytes);
}

std::vector<std::byte> encode_model(const Mlp& mlp, const ModelInfo& info) {
  if (mlp.num_layers() == 0) throw std::invalid_argument("encode_model: empty network");
  if (!mlp.all_finite()) {
    throw std::invalid_argument("encode_model: the network has NaN or infinite parameters");
  }
  const MlpShape& shape = mlp.shape();
  check_names(info.feature_names, shape.inputs, "feature names");
  check_names(info.output_names, shape.outputs, "output names");

  nlohmann::json header = {
      {"format", "sslrl-mlp"},
      {"layers", shape.layer_sizes()},
      {"hidden_activation", "sigmoid"},
      {"output_activation", std::string(to_string(shape.output))},
      {"c", shape.c},
      {"feature_scaling",
       {{"offset", vector_json(mlp.scaling().offset)},
        {"scale", vector_json(mlp.scaling().scale)}}},
      {"feature_names", info.feature_names},
      {"output_names", info.output_names},
      {"algorithm", info.algorithm},
      {"training_config", info.training_config},
      {"episodes", info.episodes},
      {"samples", info.samples},
      {"extra", info.extra},
  };
  std::size_t num_state = 0;
  if (const auto& st = info.training_state) {
    const ReplayBuffer::Snapshot& r = st->replay;
    const bool masked = r.mask.rows() > 0;
    const bool velocity = !st->velocity.empty();
    if (st->episodes != info.episodes || st->samples != info.samples) {
      throw std::invalid_argument(fmt::format(
          "encode_model: the training state has {} episodes and {} samples, the model info {} and {}",
          st->episodes, st->samples, info.episodes, info.samples));
    }
    if ((r.inputs.rows() > 0 && r.inputs.cols() != shape.inputs) ||
        (r.targets.rows() > 0 && r.targets.cols() != shape.outputs) ||
        r.targets.rows() != r.inputs.rows() || (masked && r.mask.rows() != r.inputs.rows()) ||
        (velocity && st->velocity.size() != shape.num_parameters())) {
      throw std::invalid_argument("encode_model: the training state does not fit the network");
    }
    header["training_state"] = {
        {"episodes", st->episodes},
        {"rounds", st->rounds},
        {"samples", st->samples},
        {"loss", std::isfinite(st->loss) ? nlohmann::json(st->loss) : nlohmann::json(nullptr)},
        {"eta", st->eta},
        {"replay",
         {{"capacity", r.capacity},
          {"rows", r.inputs.rows()},
          {"next", r.next},
          {"total", r.total},
          {"masked", masked}}},
        {"velocity", velocity},
        {"last_round", stats_json(st->last_round)},
        {"last_evaluation",
         st->last_evaluation ? stats_json(*st->last_evaluation) : nlohmann::json(nullptr)},
    };
    num_state = state_values(static_cast<int>(r.inputs.rows()), shape, masked, velocity);
  }
  // nlohmann writes doubles in shortest round-trip form, so c and the scaling reload exactly.
  const std::string text = header.dump();
  const std::vector<double> params = mlp.parameters();

  std::vector<std::byte> out;
  out.reserve(kMinFileBytes + 8 + text.size() + 8 * (params.size() + num_state));
  for (const char ch : kModelMagic) out.push_back(static_cast<std::byte>(ch));
  put_u32(out, kModelFormatVersion);
  put_u32(out, static_cast<std::uint32_t>(text.size()));
  for (const char ch : text) out.push_back(static_cast<std::byte>(ch));
  put_u64(out, params.size());
  put_doubles(out, params.data(), params.size());
  put_u64(out, num_state);
  if (const auto& st = info.training_state) {
    const ReplayBuffer::Snapshot& r = st->replay;
    put_doubles(out, r.inputs.data(), static_cast<std::size_t>(r.inputs.size()));
    put_doubles(out, r.targets.data(), static_cast<std::size_t>(r.targets.size()));
    put_doubles(out, r.mask.data(), static_cast<std::size_t>(r.mask.size()));
    put_doubles(out, st->velocity.data(), st->velocity.size());
  }
  put_u64(out, fnv1a64(out));
  return out;
}

LoadedModel decode_model(std::span<const std::byte> bytes, std::string_view source,
                         const std::optional<MlpShape>& expected) {
  const std::size_t size = bytes.size();
  const std::size_t magic_len = std::min(size, kModelMagic.size());
  for (std::size_t i = 0; i < magic_len; ++i) {
    if (std::to_integer<char>(bytes[i]) != kModelMagic[i]) {
      fail(source, "not an sslrl model file (wrong magic bytes)");
    }
  }
  if (size < kPrefixBytes) {
    fail(source,
         fmt::format("truncated: {} bytes, the fixed header alone needs {}", size, kPrefixBytes));
  }
  const std::uint32_t version = get_u32(bytes, 8);
  if (version < kOldestModelFormatVersion || version > kModelFormatVersion) {
    fail(source, fmt::format("format version {} is not supported (this build reads versions {} to {})",
                             version, kOldestModelFormatVersion, kModelFormatVersion));
  }
  const bool has_state_block = version >= 2;
  const std::size_t header_len = get_u32(bytes, 12);
  const std::size_t min_bytes = kMinFileBytes + (has_state_block ? 8 : 0);
  if (size < min_bytes || size - min_bytes < header_len) {
    fail(source, fmt::format("truncated: {} bytes, the {}-byte JSON header needs at least {}", size,
                             header_len, min_bytes + header_len));
  }
  const std::size_t params_at = kPrefixBytes + header_len + 8;
  const std::uint64_t num_params = get_u64(bytes, params_at - 8);
  // Compare counts before multiplying, so a corrupted count cannot overflow the size.
  const std::size_t after_params = size - params_at - 8 - (has_state_block ? 8 : 0);
  if (num_params > after_params / 8) {
    fail(source, fmt::format("truncated: {} bytes, too short for the {} parameters it declares",
                             size, num_params));
  }
  std::size_t state_at = params_at + 8 * num_params;
  std::uint64_t num_state = 0;
  if (has_state_block) {
    num_state = get_u64(bytes, state_at);
    state_at += 8;
    if (num_state > (size - state_at - 8) / 8) {
      fail(source, fmt::format("truncated: {} bytes, too short for the {} training-state values it "
                               "declares",
                               size, num_state));
    }
  }
  const std::size_t total = state_at + 8 * num_state + 8;
  if (size != total) {
    fail(source, fmt::format("{} bytes where the header declares {} ({} trailing bytes)", size,
                             total, size - total));
  }
  const std::uint64_t stored = get_u64(bytes, total - 8);
  const std::uint64_t computed = fnv1a64(bytes.first(total - 8));
  if (stored != computed) {
    fail(source, fmt::format("checksum mismatch (stored {:#018x}, computed {:#018x}): the file is "
                             "corrupted",
                             stored, computed));
  }

  nlohmann::json header;
  try {
    const auto* text = reinterpret_cast<const char*>(bytes.data() + kPrefixBytes);
    header = nlohmann::json::parse(text, text + header_len);
  } catch (const nlohmann::json::exception& e) {
    fail(source, fmt::format("bad JSON header: {}", e.what()));
  }

  LoadedModel model;
  try {
    const Fields h(header, source, "");
    h.only({"format", "layers", "hidden_activation", "output_activation", "c", "feature_scaling",
            "feature_names", "output_names", "algorithm", "training_config", "episodes", "samples",
            "extra", "training_state"});
    if (h.string("format", 16) != "sslrl-mlp") h.bad("format", "must be \"sslrl-mlp\"");
    if (h.string("hidden_activation", 16) != "sigmoid") h.bad("hidden_activation", "must be \"sigmoid\"");
    const nlohmann::json& layers = h.array("layers", -1, 2, kMaxHiddenLayers + 2);
    std::vector<int> sizes;
    for (const nlohmann::json& l : layers) {
      if (!l.is_number_integer() || l.get<std::int64_t>() < 1 || l.get<std::int64_t>() > kMaxLayerSize) {
        h.bad("layers", fmt::format("layer sizes must be integers in [1, {}]", kMaxLayerSize));
      }
      sizes.push_back(l.get<int>());
    }
    MlpShape shape;
    shape.inputs = sizes.front();
    shape.hidden.assign(sizes.begin() + 1, sizes.end() - 1);
    shape.outputs = sizes.back();
    shape.c = h.number("c", 1e-6, 1e6);
    const std::string output = h.string("output_activation", 16);
    if (output != "sigmoid" && output != "linear") {
      h.bad("output_activation", "must be \"sigmoid\" or \"linear\"");
    }
    shape.output = parse_output_activation(output);
    shape.validate();
    if (num_params != shape.num_parameters()) {
      fail(source, fmt::format("the header describes {} ({} parameters) but the file holds {}",
                               shape.describe(), shape.num_parameters(), num_params));
    }
    if (expected && !(shape == *expected)) {
      fail(source, fmt::format("shape mismatch: the file holds {}, expected {}", shape.describe(),
                               expected->describe()));
    }
    model.mlp = Mlp::zeros(shape);
    std::vector<double> params(num_params);
    for (std::size_t k = 0; k < num_params; ++k) params[k] = get_double(bytes, params_at + 8 * k);
    model.mlp.set_parameters(params);
    const Fields fs = h.object("feature_scaling");
    fs.only({"offset", "scale"});
    const auto offset = fs.finite_numbers("offset", shape.inputs);
    const auto scale = fs.finite_numbers("scale", shape.inputs);
    model.mlp.set_scaling(
        {Eigen::Map<const Eigen::VectorXd>(offset.data(), static_cast<Eigen::Index>(offset.size())),
         Eigen::Map<const Eigen::VectorXd>(scale.data(), static_cast<Eigen::Index>(scale.size()))});
    if (!model.mlp.all_finite()) fail(source, "the parameters include NaN or infinite values");
    ModelInfo& info = model.info;
    info.feature_names = h.names("feature_names", shape.inputs);
    info.output_names = h.names("output_names", shape.outputs);
    info.algorithm = h.string("algorithm", 64);
    for (const char ch : info.algorithm) {
      if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_')) {
        h.bad("algorithm", "must be a name of lower-case letters, digits and '_'");
      }
    }
    if (const auto* t = h.find("training_config"); t && !t->is_null() && !t->is_object()) {
      h.bad("training_config", "must be an object or null");
    }
    info.training_config = header.value("training_config", nlohmann::json());
    info.episodes = h.integer("episodes", 0, kMaxModelEpisodes, 0);
    info.samples = h.integer("samples", 0, kMaxModelSamples, 0);
    if (const auto* e = h.find("extra"); e && !e->is_null() && !e->is_object()) {
      h.bad("extra", "must be an object or null");
    }
    info.extra = header.value("extra", nlohmann::json());

    if (!h.find("training_state")) {
      if (num_state != 0) {
        fail(source, fmt::format("{} training-state values but no training_state in the header", num_state));
      }
      return model;
    }
    if (!has_state_block) fail(source, "a format version 1 file cannot hold a training_state");
    const Fields t = h.object("training_state");
    t.only({"episodes", "rounds", "samples", "loss", "eta", "replay", "velocity", "last_round",
            "last_evaluation"});
    LearnerState st;
    st.episodes = t.integer("episodes", 0, kMaxModelEpisodes);
    if (st.episodes != info.episodes) t.bad("episodes", fmt::format("must equal the header's episodes ({})", info.episodes));
    st.rounds = t.integer("rounds", 0, st.episodes);
    st.samples = t.integer("samples", 0, kMaxModelSamples);
    if (st.samples != info.samples) t.bad("samples", fmt::format("must equal the header's samples ({})", info.samples));
    st.loss = t.number("loss", 0.0, 1e300, true);
    st.eta = t.number("eta", 0.0, 100.0);
    const Fields r = t.object("replay");
    r.only({"capacity", "rows", "next", "total", "masked"});
    ReplayBuffer::Snapshot& snap = st.replay;
    snap.capacity = static_cast<int>(r.integer("capacity", 1, kMaxReplayWindow));
    const int rows = static_cast<int>(r.integer("rows", 0, snap.capacity));
    snap.next = static_cast<int>(r.integer("next", 0, snap.capacity - 1));
    if (rows < snap.capacity && snap.next != rows) {
      r.bad("next", fmt::format("must be the first free row ({}) while the window is not full", rows));
    }
    snap.total = r.integer("total", rows, st.samples);
    const bool masked = r.boolean("masked");
    const bool velocity = t.boolean("velocity");
    const std::size_t want = state_values(rows, shape, masked, velocity);
    if (num_state != want) {
      fail(source, fmt::format("the training state declares {} values ({} replay rows{}{}) but the "
                               "file holds {}",
                               want, rows, masked ? ", masked" : "", velocity ? ", velocity" : "",
                               num_state));
    }
    std::size_t at = state_at;
    auto read_matrix = [&](RowMatrix& m, int cols) {
      m.resize(rows, cols);
      for (Eigen::Index k = 0; k < m.size(); ++k, at += 8) m.data()[k] = get_double(bytes, at);
      if (!m.allFinite()) fail(source, "the training state includes NaN or infinite values");
    };
    read_matrix(snap.inputs, shape.inputs);
    read_matrix(snap.targets, shape.outputs);
    if (masked) read_matrix(snap.mask, shape.outputs);
    if (velocity) {
      st.velocity.resize(shape.num_parameters());
      for (double& v : st.velocity) {
        v = get_double(bytes, at);
        at += 8;
        if (!std::isfinite(v)) fail(source, "the training state includes NaN or infinite values");
      }
    }
    st.last_round = read_stats(t.object("last_round"));
    if (const nlohmann::json& e = t.at("last_evaluation"); !e.is_null()) {
      st.last_evaluation = read_stats(t.object("last_evaluation"));
      if (st.last_evaluation->after_episodes > st.episodes) {
        t.bad("last_evaluation", "was taken after more episodes than the state has done");
      }
    }
    info.training_state = std::move(st);
  } catch (const nlohmann::json::exception& e) {
    fail(source, fmt::format("bad header: {}", e.what()));
  } catch (const std::invalid_argument& e) {
    fail(source, fmt::format("bad header: {}", e.what()));
  }
  return model;
}

void save_model(const std::filesystem::path& path, const Mlp& mlp, const ModelInfo& info) {
  const std::vector<std::byte> bytes = encode_model(mlp, info);
  // Unique per process and call, so concurrent savers never share a temporary file.
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = path;
  tmp += fmt::format(".tmp.{}.{}", static_cast<long>(::getpid()), counter.fetch_add(1));
  const std::string where = path.string();
  const auto os_error = [&](std::string_view what, const std::filesystem::path& p) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(where, fmt::format("{} '{}': {}", what, p.string(), std::strerror(err)));
  };

  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    fail(where,
         fmt::format("cannot create temporary file '{}': {}", tmp.string(), std::strerror(err)));
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = ENOSPC;
      ::close(fd);
      os_error("cannot write", tmp);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    os_error("cannot flush", tmp);
  }
  if (::close(fd) != 0) os_error("cannot close", tmp);
  if (::rename(tmp.c_str(), path.c_str()) != 0) os_error("cannot rename into place from", tmp);
  // Make the rename itself durable. Failure here leaves a complete file either way.
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

LoadedModel load_model(const std::filesystem::path& path, const std::optional<MlpShape>& expected) {
  const BoundedRead r = read_regular_file(path, kMaxModelFileBytes);
  if (!r.ok()) fail(path.string(), r.error);
  return decode_model(std::as_bytes(std::span<const char>(r.bytes)), path.string(), expected);
}

LoadedModel load_model(const std::filesystem::path& path, std::span<const MlpShape> accepted) {
  LoadedModel m = load_model(path);
  if (std::find(accepted.begin(), accepted.end(), m.mlp.shape()) == accepted.end()) {
    std::string want;
    for (const MlpShape& a : accepted) want += (want.empty() ? "" : " or ") + a.describe();
    fail(path.string(), fmt::format("shape mismatch: the file holds {}, expected {}", m.mlp.shape().describe(), want));
  }
  return m;
}

namespace {

std::string column_label(const ModelInfo& info, int layer, int i) {
  if (layer == 0) {
    return info.feature_names.empty() ? fmt::format("x{}", i + 1)
                                      : info.feature_names[static_cast<std::size_t>(i)];
  }
  return fmt::format("h{}.{}", layer, i + 1);
}

std::string row_label(const Mlp& mlp, const ModelInfo& info, int layer, int j) {
  if (layer + 1 < mlp.num_layers()) return fmt::format("h{}.{}", layer + 1, j + 1);
  if (!info.output_names.empty()) return info.output_names[static_cast<std::size_t>(j)];
  return mlp.num_outputs() == 1 ? std::string("out") : fmt::format("out{}", j + 1);
}

}  // namespace

std::string weights_markdown(const Mlp& mlp, const ModelInfo& info) {
  if (mlp.num_layers() == 0) throw std::invalid_argument("weights_markdown: empty network");
  const MlpShape& shape = mlp.shape();
  std::string out = fmt::format("# Weights: {}\n\n", shape.describe());
  if (!info.algorithm.empty()) {
    out += fmt::format("Trained by {} for {} episodes ({} samples).\n\n", info.algorithm,
                       info.episodes, info.samples);
  }
  out += "Feature scaling, applied before layer 1: x' = (x - offset) * scale.\n\n";
  out += "| input | offset | scale |\n|---|---:|---:|\n";
  for (int i = 0; i < shape.inputs; ++i) {
    out += fmt::format("| {} | {:.6g} | {:.6g} |\n", column_label(info, 0, i),
                       mlp.scaling().offset[i], mlp.scaling().scale[i]);
  }
  for (int l = 0; l < mlp.num_layers(); ++l) {
    const Eigen::MatrixXd& w = mlp.weights(l);
    const bool last = l + 1 == mlp.num_layers();
    out += fmt::format("\n## Layer {}: {} {} neuron{}{}\n\n", l + 1, w.rows(),
                       last ? std::string(to_string(shape.output)) + " output" : "sigmoid hidden",
                       w.rows() == 1 ? "" : "s",
                       last && shape.output == OutputActivation::kLinear
                           ? std::string()
                           : fmt::format(" (c = {})", shape.c));
    out += "| neuron |";
    for (Eigen::Index i = 0; i < w.cols(); ++i) {
      out += fmt::format(" {} |", column_label(info, l, static_cast<int>(i)));
    }
    out += " bias |\n|---|";
    for (Eigen::Index i = 0; i <= w.cols(); ++i) out += "---:|";
    out += "\n";
    for (Eigen::Index j = 0; j < w.rows(); ++j) {
      out += fmt::format("| {} |", row_label(mlp, info, l, static_cast<int>(j)));
      for (Eigen::Index i = 0; i < w.cols(); ++i) out += fmt::format(" {:.6g} |", w(j, i));
      out += fmt::format(" {:.6g} |\n", mlp.biases(l)[j]);
    }
  }
  return out;
}

}  // namespace sslrl::rl
