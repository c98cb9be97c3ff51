#include "rl/model_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "rl/learner.hpp"
#include "rl/rng.hpp"

namespace sslrl::rl {
namespace {

namespace fs = std::filesystem;

class ModelFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("sslrl_model_file_test_{}_{}", static_cast<long>(::getpid()),
                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static Mlp network() {
    Mlp m({.inputs = 3,
           .hidden = {5, 4},
           .outputs = 2,
           .c = 1.25,
           .output = OutputActivation::kSigmoid},
          77);
    m.set_scaling(FeatureScaling::from_ranges(std::vector<double>{-3.025, -3.14159, 0.0},
                                              std::vector<double>{3.025, 3.14159, 6.5}));
    return m;
  }
  static ModelInfo info() {
    ModelInfo i;
    i.feature_names = {"D", "alpha", "v"};
    i.output_names = {"left", "right"};
    i.algorithm = "q_learning";
    i.training_config = LearnerConfig{};
    i.episodes = 1234;
    i.samples = 98765;
    i.extra = {{"task", "chain"}};
    return i;
  }
  static std::vector<char> read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static void write(const fs::path& p, const std::vector<char>& bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  // The message of the ModelFileError that loading `p` throws ("" if it loads).
  static std::string load_error(const fs::path& p,
                                const std::optional<MlpShape>& expected = std::nullopt) {
    try {
      load_model(p, expected);
    } catch (const ModelFileError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

TEST_F(ModelFile, Fnv1a64MatchesReferenceVectors) {
  const auto hash = [](std::string_view s) {
    return fnv1a64(std::as_bytes(std::span<const char>(s.data(), s.size())));
  };
  EXPECT_EQ(hash(""), 0xCBF29CE484222325ULL);
  EXPECT_EQ(hash("a"), 0xAF63DC4C8601EC8CULL);
  EXPECT_EQ(hash("foobar"), 0x85944171F73967E8ULL);
}

TEST_F(ModelFile, RoundTripGivesBitIdenticalForwardOutputs) {
  const Mlp m = network();
  const fs::path p = dir_ / "model.mlp";
  save_model(p, m, info());
  const LoadedModel back = load_model(p);
  EXPECT_TRUE(back.mlp == m);
  Rng r(3);
  RowMatrix x(50, 3);
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 3; ++j) x(i, j) = r.uniform(-4, 7);
  }
  const Eigen::MatrixXd a = m.forward(x), b = back.mlp.forward(x);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())),
            0);
}

TEST_F(ModelFile, RoundTripKeepsTheMetadata) {
  const fs::path p = dir_ / "model.mlp";
  save_model(p, network(), info());
  const ModelInfo got = load_model(p).info;
  const ModelInfo want = info();
  EXPECT_EQ(got.feature_names, want.feature_names);
  EXPECT_EQ(got.output_names, want.output_names);
  EXPECT_EQ(got.algorithm, want.algorithm);
  EXPECT_EQ(got.training_config, want.training_config);
  EXPECT_EQ(got.episodes, 1234);
  EXPECT_EQ(got.samples, 98765);
  EXPECT_EQ(got.extra, want.extra);
  EXPECT_EQ(got.training_config.get<LearnerConfig>().replay_window, LearnerConfig{}.replay_window);
}

TEST_F(ModelFile, LayoutIsMagicVersionHeaderParametersChecksum) {
  const Mlp m = network();
  const std::vector<std::byte> b = encode_model(m);
  ASSERT_GE(b.size(), 32u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data()), 8), "SSLRLMLP");
  EXPECT_EQ(std::to_integer<int>(b[8]), 1);  // version 1, little-endian
  EXPECT_EQ(std::to_integer<int>(b[9]), 0);
  std::size_t h = 0;
  for (int i = 0; i < 4; ++i) h |= std::to_integer<std::size_t>(b[12 + i]) << (8 * i);
  EXPECT_EQ(b[16], std::byte{'{'});
  EXPECT_EQ(b.size(), 16 + h + 8 + 8 * m.num_parameters() + 8);
  // The first parameter, W_0(0, 0), follows the parameter count.
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits |= std::to_integer<std::uint64_t>(b[24 + h + i]) << (8 * i);
  EXPECT_EQ(std::bit_cast<double>(bits), m.weights(0)(0, 0));
}

TEST_F(ModelFile, AnyFlippedByteIsDetected) {
  const std::vector<std::byte> good = encode_model(network(), info());
  for (std::size_t i = 0; i < good.size(); ++i) {
    std::vector<std::byte> bad = good;
    bad[i] ^= std::byte{0x20};
    EXPECT_THROW(decode_model(bad, "mem"), ModelFileError) << "byte " << i;
  }
  // On disk, the message names the file and the checksum.
  const fs::path p = dir_ / "flipped.mlp";
  std::vector<char> bytes = read((save_model(p, network()), p));
  bytes[bytes.size() / 2] ^= 0x01;
  write(p, bytes);
  const std::string msg = load_error(p);
  EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("checksum mismatch"), std::string::npos) << msg;
}

TEST_F(ModelFile, TruncatedFileIsRejectedAtEveryLength) {
  const std::vector<std::byte> good = encode_model(network(), info());
  for (std::size_t n = 0; n < good.size(); ++n) {
    EXPECT_THROW(decode_model(std::span(good).first(n), "mem"), ModelFileError) << n;
  }
  const fs::path p = dir_ / "short.mlp";
  save_model(p, network());
  std::vector<char> bytes = read(p);
  bytes.resize(bytes.size() - 9);
  write(p, bytes);
  const std::string msg = load_error(p);
  EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  // Extra bytes after the checksum are an error too.
  std::vector<std::byte> longer = good;
  longer.push_back(std::byte{0});
  EXPECT_THROW(decode_model(longer, "mem"), ModelFileError);
}

TEST_F(ModelFile, WrongMagicAndWrongVersionAreNamed) {
  const fs::path p = dir_ / "other.bin";
  write(p, {'P', 'K', 3, 4, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_NE(load_error(p).find("not an sslrl model file"), std::string::npos) << load_error(p);
  std::vector<std::byte> b = encode_model(network());
  b[8] = std::byte{2};
  try {
    decode_model(b, "v2.mlp");
    FAIL();
  } catch (const ModelFileError& e) {
    EXPECT_STREQ(e.what(),
                 "model file 'v2.mlp': format version 2 is not supported (this build reads "
                 "version 1)");
  }
  EXPECT_NE(load_error(dir_ / "missing.mlp").find("cannot open"), std::string::npos);
}

TEST_F(ModelFile, ShapeMismatchIsRejected) {
  const fs::path p = dir_ / "model.mlp";
  save_model(p, network());
  MlpShape other = network().shape();
  EXPECT_EQ(load_error(p, other), "");
  other.hidden = {5, 5};
  const std::string msg = load_error(p, other);
  EXPECT_NE(msg.find("shape mismatch: the file holds 3-5-4-2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected 3-5-5-2"), std::string::npos) << msg;
  other = network().shape();
  other.c = 1.0;
  EXPECT_NE(load_error(p, other).find("shape mismatch"), std::string::npos);
}

TEST_F(ModelFile, HeaderThatDisagreesWithThePayloadIsRejected) {
  // A well-formed file (valid checksum) whose header claims another layer size.
  std::vector<std::byte> b = encode_model(network());
  std::size_t h = 0;
  for (int i = 0; i < 4; ++i) h |= std::to_integer<std::size_t>(b[12 + i]) << (8 * i);
  std::string header(reinterpret_cast<const char*>(b.data() + 16), h);
  const auto at = header.find("[3,5,4,2]");
  ASSERT_NE(at, std::string::npos) << header;
  header.replace(at, 9, "[3,6,4,2]");
  for (std::size_t i = 0; i < h; ++i) b[16 + i] = static_cast<std::byte>(header[i]);
  b.resize(b.size() - 8);
  const std::uint64_t sum = fnv1a64(b);
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::byte>((sum >> (8 * i)) & 0xFF));
  try {
    decode_model(b, "edited.mlp");
    FAIL();
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("parameters) but the file holds"), std::string::npos)
        << e.what();
  }
}

TEST_F(ModelFile, SaveReplacesAtomicallyAndLeavesNoTemporaryFile) {
  const fs::path p = dir_ / "model.mlp";
  save_model(p, network());
  Mlp changed = network();
  changed.biases(0)[0] += 1.0;
  save_model(p, changed);
  EXPECT_TRUE(load_model(p).mlp == changed);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"model.mlp"});
  // A directory that does not exist: the error names the target, nothing is left behind.
  try {
    save_model(dir_ / "no_such_dir" / "m.mlp", network());
    FAIL();
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_dir"), std::string::npos) << e.what();
  }
}

TEST_F(ModelFile, RefusesToSaveANonFiniteNetworkOrMisfittingNames) {
  Mlp m = network();
  m.weights(1)(0, 0) = std::nan("");
  EXPECT_THROW(encode_model(m), std::invalid_argument);
  ModelInfo i = info();
  i.feature_names.pop_back();
  EXPECT_THROW(encode_model(network(), i), std::invalid_argument);
}

TEST_F(ModelFile, WeightsMarkdownHasOneTablePerLayerWithABiasColumn) {
  Mlp m = Mlp::zeros({.inputs = 2, .hidden = {3}, .outputs = 1});
  m.weights(0)(1, 0) = 0.5;
  m.biases(1)[0] = -2.25;
  ModelInfo i;
  i.feature_names = {"D", "alpha"};
  const std::string md = weights_markdown(m, i);
  EXPECT_NE(md.find("## Layer 1: 3 sigmoid hidden neurons (c = 1)"), std::string::npos) << md;
  EXPECT_NE(md.find("## Layer 2: 1 linear output neuron\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| neuron | D | alpha | bias |"), std::string::npos) << md;
  EXPECT_NE(md.find("| h1.2 | 0.5 | 0 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| neuron | h1.1 | h1.2 | h1.3 | bias |"), std::string::npos) << md;
  EXPECT_NE(md.find("| out | 0 | 0 | 0 | -2.25 |"), std::string::npos) << md;
}

}  // namespace
}  // namespace sslrl::rl
