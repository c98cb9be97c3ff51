#include "rl/mlp.hpp"

#include <fmt/format.h>

#include <cmath>

#include "rl/fast_exp.hpp"
#include "rl/products.hpp"
#include "rl/rng.hpp"

namespace sslrl::rl {

std::string_view to_string(OutputActivation a) {
  switch (a) {
    case OutputActivation::kSigmoid:
      return "sigmoid";
    case OutputActivation::kLinear:
      return "linear";
  }
  return "unknown";
}

OutputActivation parse_output_activation(std::string_view name) {
  if (name == "sigmoid") return OutputActivation::kSigmoid;
  if (name == "linear") return OutputActivation::kLinear;
  throw std::invalid_argument(
      fmt::format("unknown output activation '{}' (allowed: sigmoid, linear)", name));
}

std::vector<int> MlpShape::layer_sizes() const {
  std::vector<int> sizes;
  sizes.reserve(hidden.size() + 2);
  sizes.push_back(inputs);
  sizes.insert(sizes.end(), hidden.begin(), hidden.end());
  sizes.push_back(outputs);
  return sizes;
}

std::string MlpShape::describe() const {
  return fmt::format("{}, sigmoid c={}, {} output", fmt::join(layer_sizes(), "-"), c,
                     to_string(output));
}

std::size_t MlpShape::num_parameters() const {
  const std::vector<int> sizes = layer_sizes();
  std::size_t n = 0;
  for (std::size_t l = 1; l < sizes.size(); ++l) {
    n += static_cast<std::size_t>(sizes[l]) * static_cast<std::size_t>(sizes[l - 1] + 1);
  }
  return n;
}

void MlpShape::validate() const {
  if (inputs < 1) throw std::invalid_argument(fmt::format("mlp inputs = {}: must be >= 1", inputs));
  if (outputs < 1) {
    throw std::invalid_argument(fmt::format("mlp outputs = {}: must be >= 1", outputs));
  }
  for (std::size_t i = 0; i < hidden.size(); ++i) {
    if (hidden[i] < 1) {
      throw std::invalid_argument(
          fmt::format("mlp hidden[{}] = {}: every hidden layer needs >= 1 neuron", i, hidden[i]));
    }
  }
  if (!(c > 0.0) || !std::isfinite(c)) {
    throw std::invalid_argument(fmt::format("mlp c = {}: the sigmoid shape must be > 0", c));
  }
}

FeatureScaling FeatureScaling::identity(int inputs) {
  return {Eigen::VectorXd::Zero(inputs), Eigen::VectorXd::Ones(inputs)};
}

FeatureScaling FeatureScaling::from_ranges(std::span<const double> lo, std::span<const double> hi) {
  if (lo.size() != hi.size()) {
    throw std::invalid_argument(
        fmt::format("feature ranges: {} lower bounds but {} upper bounds", lo.size(), hi.size()));
  }
  const auto n = static_cast<Eigen::Index>(lo.size());
  FeatureScaling s{Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const double a = lo[static_cast<std::size_t>(i)];
    const double b = hi[static_cast<std::size_t>(i)];
    if (!(b > a) || !std::isfinite(a) || !std::isfinite(b)) {
      throw std::invalid_argument(
          fmt::format("feature range {}: [{}, {}] must be finite with hi > lo", i, a, b));
    }
    s.offset[i] = 0.5 * (a + b);
    s.scale[i] = 2.0 / (b - a);
  }
  return s;
}

void FeatureScaling::validate(int inputs) const {
  if (offset.size() != inputs || scale.size() != inputs) {
    throw std::invalid_argument(
        fmt::format("feature scaling has {} offsets and {} scales, the network has {} inputs",
                    offset.size(), scale.size(), inputs));
  }
  if (!offset.allFinite() || !scale.allFinite()) {
    throw std::invalid_argument("feature scaling has a non-finite offset or scale");
  }
}

void MlpWorkspace::prepare(const Mlp& mlp, Eigen::Index rows) {
  const std::size_t layers = static_cast<std::size_t>(mlp.num_layers());
  if (act_.size() != layers + 1) act_.assign(layers + 1, Eigen::MatrixXd());
  act_[0].resize(rows, mlp.num_inputs());
  for (std::size_t l = 0; l < layers; ++l) {
    act_[l + 1].resize(rows, mlp.weights(static_cast<int>(l)).rows());
  }
}

Mlp Mlp::zeros(const MlpShape& shape) {
  shape.validate();
  Mlp m;
  m.shape_ = shape;
  const std::vector<int> sizes = shape.layer_sizes();
  for (std::size_t l = 1; l < sizes.size(); ++l) {
    m.weights_.push_back(Eigen::MatrixXd::Zero(sizes[l], sizes[l - 1]));
    m.biases_.push_back(Eigen::VectorXd::Zero(sizes[l]));
  }
  m.scaling_ = FeatureScaling::identity(shape.inputs);
  return m;
}

Mlp::Mlp(const MlpShape& shape, std::uint64_t seed) : Mlp(zeros(shape)) {
  Rng rng(seed);
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    Eigen::MatrixXd& w = weights_[l];
    const double bound = 1.0 / std::sqrt(static_cast<double>(w.cols()));
    for (Eigen::Index j = 0; j < w.rows(); ++j) {
      for (Eigen::Index i = 0; i < w.cols(); ++i) w(j, i) = rng.uniform(-bound, bound);
    }
    for (Eigen::Index j = 0; j < biases_[l].size(); ++j) {
      biases_[l][j] = rng.uniform(-bound, bound);
    }
  }
}

void Mlp::set_scaling(FeatureScaling scaling) {
  scaling.validate(shape_.inputs);
  scaling_ = std::move(scaling);
}

void Mlp::get_parameters(std::span<double> out) const {
  if (out.size() != num_parameters()) {
    throw std::invalid_argument(fmt::format(
        "get_parameters: buffer holds {} values, network has {}", out.size(), num_parameters()));
  }
  std::size_t k = 0;
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    const Eigen::MatrixXd& w = weights_[l];
    for (Eigen::Index j = 0; j < w.rows(); ++j) {
      for (Eigen::Index i = 0; i < w.cols(); ++i) out[k++] = w(j, i);
    }
    for (Eigen::Index j = 0; j < biases_[l].size(); ++j) out[k++] = biases_[l][j];
  }
}

void Mlp::set_parameters(std::span<const double> in) {
  if (in.size() != num_parameters()) {
    throw std::invalid_argument(
        fmt::format("set_parameters: got {} values, network has {}", in.size(), num_parameters()));
  }
  std::size_t k = 0;
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    Eigen::MatrixXd& w = weights_[l];
    for (Eigen::Index j = 0; j < w.rows(); ++j) {
      for (Eigen::Index i = 0; i < w.cols(); ++i) w(j, i) = in[k++];
    }
    for (Eigen::Index j = 0; j < biases_[l].size(); ++j) biases_[l][j] = in[k++];
  }
}

std::vector<double> Mlp::parameters() const {
  std::vector<double> p(num_parameters());
  get_parameters(p);
  return p;
}

bool Mlp::all_finite() const {
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    if (!weights_[l].allFinite() || !biases_[l].allFinite()) return false;
  }
  return scaling_.offset.allFinite() && scaling_.scale.allFinite();
}

void Mlp::check_input_cols(Eigen::Index cols) const {
  if (weights_.empty()) throw std::logic_error("forward on an empty Mlp");
  if (cols != shape_.inputs) {
    throw std::invalid_argument(fmt::format("forward: input has {} columns, network {} expects {}",
                                            cols, shape_.describe(), shape_.inputs));
  }
}

void Mlp::propagate(MlpWorkspace& ws) const {
  const std::size_t layers = weights_.size();
  const double c = shape_.c;
  for (std::size_t l = 0; l < layers; ++l) {
    Eigen::MatrixXd& out = ws.act_[l + 1];
    product_abt(ws.act_[l], weights_[l], out);  // out = act * W^T, Eigen's bits
    out.rowwise() += biases_[l].transpose();
    const bool last = l + 1 == layers;
    if (!last || shape_.output == OutputActivation::kSigmoid) {
      // 1 / (1 + e^(-c h)) element by element, e^ by rl::fast_exp (the same bits on every
      // machine; Eigen's vectorised exp on baseline x86-64, SSE2, is about 1.7 times slower
      // than a libm call: docs/performance.md), two at a time in SSE2 (rl::sigmoid_f64).
      sigmoid_f64(out.data(), out.size(), c);
    }
  }
}

const Eigen::MatrixXd& Mlp::forward_one(std::span<const double> x, MlpWorkspace& ws) const {
  check_input_cols(static_cast<Eigen::Index>(x.size()));
  return forward(
      Eigen::Map<const Eigen::RowVectorXd>(x.data(), static_cast<Eigen::Index>(x.size())), ws);
}

double Mlp::value(std::span<const double> x, MlpWorkspace& ws) const {
  return forward_one(x, ws)(0, 0);
}

double Mlp::sigmoid(double h) const {
  return 1.0 / (1.0 + fast_exp(-shape_.c * h));
}

bool Mlp::operator==(const Mlp& o) const {
  if (!(shape_ == o.shape_) || !(scaling_ == o.scaling_)) return false;
  if (weights_.size() != o.weights_.size()) return false;
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    if (weights_[l] != o.weights_[l] || biases_[l] != o.biases_[l]) return false;
  }
  return true;
}

}  // namespace sslrl::rl
