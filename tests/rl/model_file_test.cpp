#include "rl/model_file.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <bit>
#include <cmath>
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

  // A checkpoint: the network and a learner state with a replay window, a velocity and both
  // statistics, as sslrl train writes them.
  static ModelInfo checkpoint_info() {
    ModelInfo i = info();
    LearnerState st;
    st.episodes = i.episodes;
    st.rounds = 60;
    st.samples = i.samples;
    st.loss = 0.125;
    st.eta = 0.05;
    st.replay.capacity = 7;
    st.replay.next = 5;
    st.replay.total = 5;
    st.replay.inputs = RowMatrix::Constant(5, 3, 0.25);
    st.replay.targets = RowMatrix::Constant(5, 2, -1.5);
    st.replay.targets(4, 1) = 3.0;
    st.velocity.assign(network().num_parameters(), 1e-3);
    st.last_round.after_episodes = 1234;
    st.last_round.add({kOutcomeSuccess, 1.0, 12});
    st.last_round.add({2, -1.0, 30});
    st.last_evaluation = st.last_round;
    st.last_evaluation->after_episodes = 1000;
    i.training_state = st;
    return i;
  }
  // The bytes with the JSON header replaced by edit(header) and the checksum recomputed: a
  // hand-edited file that the checksum cannot catch.
  template <class Edit>
  static std::vector<std::byte> with_header(std::vector<std::byte> b, Edit edit) {
    std::size_t h = 0;
    for (int i = 0; i < 4; ++i) h |= std::to_integer<std::size_t>(b[12 + i]) << (8 * i);
    nlohmann::json header = nlohmann::json::parse(std::string(reinterpret_cast<const char*>(b.data() + 16), h));
    edit(header);
    const std::string text = header.dump();
    std::vector<std::byte> out(b.begin(), b.begin() + 12);
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::byte>((text.size() >> (8 * i)) & 0xFF));
    for (const char c : text) out.push_back(static_cast<std::byte>(c));
    out.insert(out.end(), b.begin() + 16 + static_cast<std::ptrdiff_t>(h), b.end() - 8);
    const std::uint64_t sum = fnv1a64(out);
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::byte>((sum >> (8 * i)) & 0xFF));
    return out;
  }
  static std::string decode_error(const std::vector<std::byte>& b) {
    try {
      decode_model(b, "edited.sslrl");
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

TEST_F(ModelFile, LayoutIsMagicVersionHeaderParametersStateChecksum) {
  const Mlp m = network();
  const std::vector<std::byte> b = encode_model(m);
  ASSERT_GE(b.size(), 40u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data()), 8), "SSLRLMLP");
  EXPECT_EQ(std::to_integer<int>(b[8]), 2);  // version 2, little-endian
  EXPECT_EQ(std::to_integer<int>(b[9]), 0);
  std::size_t h = 0;
  for (int i = 0; i < 4; ++i) h |= std::to_integer<std::size_t>(b[12 + i]) << (8 * i);
  EXPECT_EQ(b[16], std::byte{'{'});
  // A plain model: no training-state values (S = 0).
  EXPECT_EQ(b.size(), 16 + h + 8 + 8 * m.num_parameters() + 8 + 8);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(b[24 + h + 8 * m.num_parameters() + i], std::byte{0});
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
  b[8] = std::byte{3};
  try {
    decode_model(b, "v3.mlp");
    FAIL();
  } catch (const ModelFileError& e) {
    EXPECT_STREQ(e.what(),
                 "model file 'v3.mlp': format version 3 is not supported (this build reads "
                 "versions 1 to 2)");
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

TEST_F(ModelFile, CheckpointRoundTripsTheTrainingState) {
  const ModelInfo want = checkpoint_info();
  const fs::path p = dir_ / "model.sslrl";
  save_model(p, network(), want);
  const LoadedModel back = load_model(p);
  ASSERT_TRUE(back.info.training_state.has_value());
  const LearnerState& a = *back.info.training_state;
  const LearnerState& b = *want.training_state;
  EXPECT_EQ(a.episodes, b.episodes);
  EXPECT_EQ(a.rounds, b.rounds);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.loss, b.loss);
  EXPECT_EQ(a.eta, b.eta);
  EXPECT_EQ(a.replay.capacity, b.replay.capacity);
  EXPECT_EQ(a.replay.next, b.replay.next);
  EXPECT_EQ(a.replay.total, b.replay.total);
  EXPECT_EQ(a.replay.inputs, b.replay.inputs);
  EXPECT_EQ(a.replay.targets, b.replay.targets);
  EXPECT_EQ(a.replay.mask.rows(), 0);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.last_round.outcomes, b.last_round.outcomes);
  EXPECT_EQ(a.last_round.sum_steps, b.last_round.sum_steps);
  ASSERT_TRUE(a.last_evaluation.has_value());
  EXPECT_EQ(a.last_evaluation->after_episodes, 1000);
  EXPECT_EQ(model_hash(back.mlp, a), model_hash(network(), b));
  // The hash sees the state, not only the network.
  LearnerState other = b;
  other.replay.targets(0, 0) += 1e-12;
  EXPECT_NE(model_hash(network(), other), model_hash(network(), b));
  EXPECT_NE(model_hash(network(), b), model_hash(network()));
}

TEST_F(ModelFile, Version1FilesStillLoadAsPlainModels) {
  // A version 1 file is a version 2 plain model without the S field.
  std::vector<std::byte> b = encode_model(network(), info());
  std::size_t h = 0;
  for (int i = 0; i < 4; ++i) h |= std::to_integer<std::size_t>(b[12 + i]) << (8 * i);
  const std::size_t state_field = 24 + h + 8 * network().num_parameters();
  b.erase(b.begin() + static_cast<std::ptrdiff_t>(state_field), b.begin() + static_cast<std::ptrdiff_t>(state_field + 8));
  b[8] = std::byte{1};
  b.resize(b.size() - 8);
  const std::uint64_t sum = fnv1a64(b);
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::byte>((sum >> (8 * i)) & 0xFF));
  const LoadedModel m = decode_model(b, "v1.mlp");
  EXPECT_TRUE(m.mlp == network());
  EXPECT_EQ(m.info.episodes, 1234);
  EXPECT_FALSE(m.info.training_state.has_value());
}

TEST_F(ModelFile, NonRegularOrOversizedFilesAreRefusedUnread) {
  // /dev/zero would otherwise be read for ever; a FIFO without a writer would block the open.
  EXPECT_NE(load_error("/dev/zero").find("a character device, not a regular file"), std::string::npos)
      << load_error("/dev/zero");
  const fs::path fifo = dir_ / "model.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_NE(load_error(fifo).find("a FIFO, not a regular file"), std::string::npos) << load_error(fifo);
  EXPECT_NE(load_error(dir_).find("a directory"), std::string::npos) << load_error(dir_);
}

struct HostileValue {
  const char* pointer;  // JSON pointer into the header
  const char* value;    // JSON text put there
  const char* named;    // what the message must name
};

// Every header field, with a valid checksum and a value it must not take.
const HostileValue kHostile[] = {
    {"/episodes", "1e300", "'episodes' = 1e+300"},
    {"/episodes", "-5", "'episodes' = -5"},
    {"/episodes", "\"12\"", "'episodes'"},
    {"/episodes", "9223372036854775807", "'episodes'"},
    {"/samples", "-1", "'samples'"},
    {"/samples", "1.5", "'samples'"},
    {"/format", "\"other\"", "'format'"},
    {"/layers", "[3, 5, 4]", "parameters) but the file holds"},
    {"/layers", "[3, 1e300, 4, 2]", "'layers'"},
    {"/layers", "[3, -5, 4, 2]", "'layers'"},
    {"/layers", "\"3-5-4-2\"", "'layers'"},
    {"/layers", "[3,1,1,1,1,1,1,1,1,1,1,2]", "'layers'"},
    {"/hidden_activation", "\"relu\"", "'hidden_activation'"},
    {"/output_activation", "\"softmax\"", "'output_activation'"},
    {"/output_activation", "7", "'output_activation'"},
    {"/c", "0", "'c'"},
    {"/c", "1e300", "'c'"},
    {"/c", "\"1\"", "'c'"},
    {"/feature_scaling/offset", "[0, 0]", "'feature_scaling.offset'"},
    {"/feature_scaling/scale", "[1, \"x\", 1]", "'feature_scaling.scale'"},
    {"/feature_scaling/extra", "1", "'feature_scaling.extra'"},
    {"/feature_names", "[\"a\", \"b\"]", "'feature_names'"},
    {"/feature_names", "[1, 2, 3]", "'feature_names'"},
    {"/output_names", "\"left\"", "'output_names'"},
    {"/algorithm", "\"../../etc\"", "'algorithm'"},
    {"/algorithm", "5", "'algorithm'"},
    {"/training_config", "\"fast\"", "'training_config'"},
    {"/extra", "[1, 2]", "'extra'"},
    {"/unknown_key", "1", "'unknown_key'"},
    {"/training_state/episodes", "1e300", "'training_state.episodes'"},
    {"/training_state/episodes", "1233", "'training_state.episodes'"},
    {"/training_state/rounds", "-1", "'training_state.rounds'"},
    {"/training_state/rounds", "99999", "'training_state.rounds'"},
    {"/training_state/samples", "5", "'training_state.samples'"},
    {"/training_state/loss", "-1", "'training_state.loss'"},
    {"/training_state/loss", "\"small\"", "'training_state.loss'"},
    {"/training_state/eta", "1e300", "'training_state.eta'"},
    {"/training_state/replay/capacity", "0", "'training_state.replay.capacity'"},
    {"/training_state/replay/capacity", "1e300", "'training_state.replay.capacity'"},
    {"/training_state/replay/capacity", "2000000000", "'training_state.replay.capacity'"},
    {"/training_state/replay/rows", "8", "'training_state.replay.rows'"},
    {"/training_state/replay/rows", "-1", "'training_state.replay.rows'"},
    {"/training_state/replay/next", "7", "'training_state.replay.next'"},
    {"/training_state/replay/next", "2", "'training_state.replay.next'"},
    {"/training_state/replay/total", "4", "'training_state.replay.total'"},
    {"/training_state/replay/masked", "\"no\"", "'training_state.replay.masked'"},
    {"/training_state/velocity", "1", "'training_state.velocity'"},
    {"/training_state/last_round/episodes", "1e300", "'training_state.last_round.episodes'"},
    {"/training_state/last_round/outcomes", "{\"x\": 2}", "'training_state.last_round.outcomes'"},
    {"/training_state/last_round/outcomes", "{\"1\": 5}", "'training_state.last_round.outcomes.1'"},
    {"/training_state/last_round/sum_return", "\"x\"", "'training_state.last_round.sum_return'"},
    {"/training_state/last_round/sum_success_steps", "1000", "'training_state.last_round.sum_success_steps'"},
    {"/training_state/last_evaluation/after_episodes", "5000", "'training_state.last_evaluation'"},
    {"/training_state/last_evaluation", "7", "'training_state.last_evaluation'"},
};

TEST_F(ModelFile, EveryHeaderFieldIsRangeCheckedDespiteAValidChecksum) {
  const std::vector<std::byte> good = encode_model(network(), checkpoint_info());
  ASSERT_EQ(decode_error(with_header(good, [](nlohmann::json&) {})), "");
  for (const HostileValue& h : kHostile) {
    const std::vector<std::byte> bad = with_header(good, [&](nlohmann::json& j) {
      j[nlohmann::json::json_pointer(h.pointer)] = nlohmann::json::parse(h.value);
    });
    const std::string msg = decode_error(bad);
    EXPECT_NE(msg.find("model file 'edited.sslrl': "), std::string::npos) << h.pointer << " = " << h.value << ": " << msg;
    EXPECT_NE(msg.find(h.named), std::string::npos) << h.pointer << " = " << h.value << ": " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  // Missing required keys are named too.
  for (const char* key : {"/layers", "/c", "/feature_scaling", "/training_state/replay"}) {
    const std::string msg = decode_error(with_header(good, [&](nlohmann::json& j) {
      j.at(nlohmann::json::json_pointer(key).parent_pointer()).erase(nlohmann::json::json_pointer(key).back());
    }));
    EXPECT_NE(msg.find("is missing"), std::string::npos) << key << ": " << msg;
  }
}

TEST_F(ModelFile, TrainingStateValuesMustMatchTheHeader) {
  const std::vector<std::byte> good = encode_model(network(), checkpoint_info());
  // Declaring a masked window (more values than the file holds) or no velocity (fewer).
  for (const auto& kv : {std::pair{"/training_state/replay/masked", "true"},
                         std::pair{"/training_state/velocity", "false"}}) {
    // Named copies: clang 14 cannot capture a structured binding in a lambda.
    const char* key = kv.first;
    const char* value = kv.second;
    const std::string msg = decode_error(with_header(good, [&](nlohmann::json& j) {
      j[nlohmann::json::json_pointer(key)] = nlohmann::json::parse(value);
    }));
    EXPECT_NE(msg.find("the training state declares"), std::string::npos) << key << ": " << msg;
  }
  // A NaN among the replay rows.
  std::vector<std::byte> b = good;
  std::size_t h = 0;
  for (int i = 0; i < 4; ++i) h |= std::to_integer<std::size_t>(b[12 + i]) << (8 * i);
  const std::size_t first_state_value = 16 + h + 8 + 8 * network().num_parameters() + 8;
  const std::uint64_t nan = std::bit_cast<std::uint64_t>(std::nan(""));
  for (int i = 0; i < 8; ++i) b[first_state_value + i] = static_cast<std::byte>((nan >> (8 * i)) & 0xFF);
  b.resize(b.size() - 8);
  const std::uint64_t sum = fnv1a64(b);
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::byte>((sum >> (8 * i)) & 0xFF));
  EXPECT_NE(decode_error(b).find("NaN or infinite"), std::string::npos) << decode_error(b);
}

}  // namespace
}  // namespace sslrl::rl
