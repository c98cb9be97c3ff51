#include "rl/model_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

namespace sslrl::rl {

namespace {

constexpr std::size_t kPrefixBytes = 16;  // magic, version, header length
constexpr std::size_t kMinFileBytes = kPrefixBytes + 8 + 8;

void put_u32(std::vector<std::byte>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xFFu));
}
void put_u64(std::vector<std::byte>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xFFu));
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

}  // namespace

std::uint64_t fnv1a64(std::span<const std::byte> bytes) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (const std::byte b : bytes) {
    h ^= std::to_integer<std::uint64_t>(b);
    h *= 0x100000001B3ULL;
  }
  return h;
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
  // nlohmann writes doubles in shortest round-trip form, so c and the scaling reload exactly.
  const std::string text = header.dump();
  const std::vector<double> params = mlp.parameters();

  std::vector<std::byte> out;
  out.reserve(kMinFileBytes + text.size() + 8 * params.size());
  for (const char ch : kModelMagic) out.push_back(static_cast<std::byte>(ch));
  put_u32(out, kModelFormatVersion);
  put_u32(out, static_cast<std::uint32_t>(text.size()));
  for (const char ch : text) out.push_back(static_cast<std::byte>(ch));
  put_u64(out, params.size());
  for (const double p : params) put_u64(out, std::bit_cast<std::uint64_t>(p));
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
  if (version != kModelFormatVersion) {
    fail(source, fmt::format("format version {} is not supported (this build reads version {})",
                             version, kModelFormatVersion));
  }
  const std::size_t header_len = get_u32(bytes, 12);
  if (size < kMinFileBytes + header_len) {
    fail(source, fmt::format("truncated: {} bytes, the {}-byte JSON header needs at least {}", size,
                             header_len, kMinFileBytes + header_len));
  }
  const std::size_t params_at = kPrefixBytes + header_len + 8;
  const std::uint64_t num_params = get_u64(bytes, params_at - 8);
  // Compare counts before multiplying, so a corrupted count cannot overflow the size.
  if (num_params > (size - params_at - 8) / 8) {
    fail(source, fmt::format("truncated: {} bytes, too short for the {} parameters it declares",
                             size, num_params));
  }
  const std::size_t total = params_at + 8 * num_params + 8;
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
    if (header.value("format", std::string()) != "sslrl-mlp") {
      throw std::invalid_argument("header format is not 'sslrl-mlp'");
    }
    if (header.at("hidden_activation").get<std::string>() != "sigmoid") {
      throw std::invalid_argument("hidden_activation must be 'sigmoid'");
    }
    const auto layers = header.at("layers").get<std::vector<int>>();
    if (layers.size() < 2) throw std::invalid_argument("layers needs inputs and outputs");
    MlpShape shape;
    shape.inputs = layers.front();
    shape.hidden.assign(layers.begin() + 1, layers.end() - 1);
    shape.outputs = layers.back();
    shape.c = header.at("c").get<double>();
    shape.output = parse_output_activation(header.at("output_activation").get<std::string>());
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
    for (std::size_t k = 0; k < num_params; ++k) {
      params[k] = std::bit_cast<double>(get_u64(bytes, params_at + 8 * k));
    }
    model.mlp.set_parameters(params);
    const auto& fs = header.at("feature_scaling");
    const auto offset = fs.at("offset").get<std::vector<double>>();
    const auto scale = fs.at("scale").get<std::vector<double>>();
    model.mlp.set_scaling(
        {Eigen::Map<const Eigen::VectorXd>(offset.data(), static_cast<Eigen::Index>(offset.size())),
         Eigen::Map<const Eigen::VectorXd>(scale.data(), static_cast<Eigen::Index>(scale.size()))});
    if (!model.mlp.all_finite()) throw std::invalid_argument("non-finite parameters");
    ModelInfo& info = model.info;
    info.feature_names = header.value("feature_names", std::vector<std::string>());
    info.output_names = header.value("output_names", std::vector<std::string>());
    check_names(info.feature_names, shape.inputs, "feature names");
    check_names(info.output_names, shape.outputs, "output names");
    info.algorithm = header.value("algorithm", std::string());
    info.training_config = header.value("training_config", nlohmann::json());
    info.episodes = header.value("episodes", std::int64_t{0});
    info.samples = header.value("samples", std::int64_t{0});
    info.extra = header.value("extra", nlohmann::json());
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
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    fail(path.string(), fmt::format("cannot open: {}", std::strerror(err)));
  }
  std::vector<char> raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail(path.string(), "read error");
  return decode_model(std::as_bytes(std::span<const char>(raw)), path.string(), expected);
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
