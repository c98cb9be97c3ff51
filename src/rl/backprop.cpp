#include "rl/backprop.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include "rl/fast_exp.hpp"
#include "rl/products.hpp"

namespace sslrl::rl {

namespace {

// True if every row of `mask` has exactly one nonzero entry and it is 1.0 (a row of zeros, a
// 0.5, two 1s or a NaN anywhere: false; a -0.0 counts as 0); then action[i] is the column of
// row i's 1 and taken[i] its target. `columns` is 0, 1, ..., cols - 1. Three of Eigen's
// vectorised sums per row, each exact here: v (1 - v) is 0 for v = 0 and 1 only (and NaN
// for a NaN, inf for an inf), so the first is 0 iff every entry is 0 or 1; of zeros and ones
// the second is the number of ones, and with a single one the third is its column.
bool one_hot_rows(const Eigen::Ref<const RowMatrix>& targets,
                  const Eigen::Ref<const RowMatrix>& mask, const Eigen::RowVectorXd& columns,
                  std::vector<Eigen::Index>& action, Eigen::VectorXd& taken) {
  const Eigen::Index rows = mask.rows();
  action.resize(static_cast<std::size_t>(rows));
  taken.resize(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const auto row = mask.row(i);
    if ((row.array() * (1.0 - row.array())).abs().sum() != 0.0 || row.sum() != 1.0) return false;
    action[static_cast<std::size_t>(i)] = static_cast<Eigen::Index>(row.dot(columns));
  }
  // The targets in a loop of their own: one cache line per row, independent loads.
  for (Eigen::Index i = 0; i < rows; ++i) taken[i] = targets(i, action[static_cast<std::size_t>(i)]);
  return true;
}

template <class T>
using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <class T>
using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// The hidden layers' sigmoid in place, as Mlp::propagate computes it (the same bits).
void sigmoid_in_place(Eigen::MatrixXd& h, double c) { sigmoid_f64(h.data(), h.size(), c); }
// The same in float, vectorised (rl::sigmoid_f32).
void sigmoid_in_place(Eigen::MatrixXf& h, float c) { sigmoid_f32(h.data(), h.size(), c); }
double exp_of(double x) { return fast_exp(x); }
float exp_of(float x) { return fast_expf(x); }

// Where a chunk's gradient sums go: straight into `out` in double; in float into the chunk's
// buffers `w`, which widen_sums() then copies into `out`.
template <class T, class Buffers>
std::vector<Mat<T>>& weight_sums(Buffers& w, Gradients& out) {
  if constexpr (std::is_same_v<T, double>) {
    return out.weights;
  } else {
    return w.gw;
  }
}
template <class T, class Buffers>
std::vector<Vec<T>>& bias_sums(Buffers& w, Gradients& out) {
  if constexpr (std::is_same_v<T, double>) {
    return out.biases;
  } else {
    return w.gb;
  }
}
template <class T, class Buffers>
void widen_sums(const Buffers& w, Gradients& out) {
  if constexpr (!std::is_same_v<T, double>) {
    for (std::size_t l = 0; l < out.weights.size(); ++l) {
      out.weights[l] = w.gw[l].template cast<double>();
      out.biases[l] = w.gb[l].template cast<double>();
    }
  }
}

// The network a gradient is computed with: the Mlp's own weights (float64) or their float
// copies (float32), and the scaling, which is applied in double before the inputs are rounded.
template <class T>
struct Net {
  const std::vector<Mat<T>>& weights;
  const std::vector<Vec<T>>& biases;
  const FeatureScaling& scaling;
  OutputActivation output;
};

// act[0] = the scaled inputs, act[l + 1] = the output of layer l for l < count, with
// Mlp::forward's expressions (so in double the same bits); the output layer's activation only
// if it is among them.
template <class T>
void forward_layers(const Net<T>& net, const Eigen::Ref<const RowMatrix>& inputs, std::size_t count,
                    T c, std::vector<Mat<T>>& act) {
  if (act.size() < count + 1) act.resize(count + 1);
  const auto scaled = ((inputs.rowwise() - net.scaling.offset.transpose()).array().rowwise() *
                       net.scaling.scale.transpose().array())
                          .matrix();
  if constexpr (std::is_same_v<T, double>) {
    act[0].noalias() = scaled;
  } else {
    act[0] = scaled.template cast<T>();
  }
  const std::size_t layers = net.weights.size();
  for (std::size_t l = 0; l < count; ++l) {
    Mat<T>& a = act[l + 1];
    a.resize(inputs.rows(), net.weights[l].rows());
    if constexpr (std::is_same_v<T, double>) {
      product_abt(act[l], net.weights[l], a);  // a = act * W^T with Eigen's bits
    } else {
      a.noalias() = act[l] * net.weights[l].transpose();
    }
    a.rowwise() += net.biases[l].transpose();
    if (l + 1 < layers || net.output == OutputActivation::kSigmoid) sigmoid_in_place(a, c);
  }
}

// Layers top, top - 1, ..., 0 of back-propagation with delta[top] given: each layer's weight
// and bias gradients (sums over the rows) and, below it, the delta of the layer before.
template <class T>
void backward_from(const Net<T>& net, const std::vector<Mat<T>>& act, std::vector<Mat<T>>& delta,
                   std::size_t top, T c, std::vector<Mat<T>>& gw, std::vector<Vec<T>>& gb,
                   std::vector<double>& scratch) {
  for (std::size_t l = top + 1; l-- > 0;) {
    const Mat<T>& d = delta[l];
    if constexpr (std::is_same_v<T, double>) {
      product_atb(d, act[l], gw[l], scratch);  // gw = d^T * act with Eigen's bits
    } else {
      gw[l].noalias() = d.transpose() * act[l];
    }
    gb[l].noalias() = d.colwise().sum().transpose();
    if (l > 0) {
      Mat<T>& d_prev = delta[l - 1];
      d_prev.resize(d.rows(), net.weights[l].cols());
      if constexpr (std::is_same_v<T, double>) {
        product_ab(d, net.weights[l], d_prev);  // d_prev = d * W with Eigen's bits
      } else {
        d_prev.noalias() = d * net.weights[l];
      }
      d_prev.array() *= c * act[l].array() * (T(1) - act[l].array());
    }
  }
}

}  // namespace

std::string_view to_string(Precision p) {
  return p == Precision::kFloat32 ? "float32" : "float64";
}

Precision parse_precision(std::string_view name) {
  if (name == "float64") return Precision::kFloat64;
  if (name == "float32") return Precision::kFloat32;
  throw std::invalid_argument(
      fmt::format("precision '{}': allowed: float64, float32", name));
}

void BackpropConfig::validate() const {
  if (minibatch < 0) {
    throw std::invalid_argument(
        fmt::format("backprop minibatch = {}: must be >= 0 (0 = all samples)", minibatch));
  }
  if (epochs < 1)
    throw std::invalid_argument(fmt::format("backprop epochs = {}: must be >= 1", epochs));
  if (!(momentum >= 0.0 && momentum < 1.0)) {
    throw std::invalid_argument(fmt::format("backprop momentum = {}: must be in [0, 1)", momentum));
  }
}

std::vector<double> Gradients::flat() const {
  std::vector<double> out;
  for (std::size_t l = 0; l < weights.size(); ++l) {
    const Eigen::MatrixXd& w = weights[l];
    for (Eigen::Index j = 0; j < w.rows(); ++j) {
      for (Eigen::Index i = 0; i < w.cols(); ++i) out.push_back(w(j, i));
    }
    for (Eigen::Index j = 0; j < biases[l].size(); ++j) out.push_back(biases[l][j]);
  }
  return out;
}

Backprop::Backprop(const MlpShape& shape) : shape_(shape) {
  shape_.validate();
  const std::vector<int> sizes = shape_.layer_sizes();
  for (std::size_t l = 1; l < sizes.size(); ++l) {
    grad_.weights.push_back(Eigen::MatrixXd::Zero(sizes[l], sizes[l - 1]));
    grad_.biases.push_back(Eigen::VectorXd::Zero(sizes[l]));
  }
  velocity_ = grad_;
  columns_.resize(shape_.outputs);
  for (Eigen::Index k = 0; k < columns_.size(); ++k) columns_[k] = static_cast<double>(k);
  set_thread_pool(nullptr);
}

void Backprop::set_thread_pool(ThreadPool* pool) {
  pool_ = pool;
  workers_.resize(static_cast<std::size_t>(pool ? pool->size() : 1));
  const std::size_t layers = grad_.weights.size();
  for (ChunkWorkspace& w : workers_) {
    w.f64.delta.resize(layers);
    w.f32.delta.resize(layers);
    w.f32.gw.resize(layers);
    w.f32.gb.resize(layers);
  }
}

void Backprop::reset_momentum() {
  for (auto& w : velocity_.weights) w.setZero();
  for (auto& b : velocity_.biases) b.setZero();
}

void Backprop::set_velocity(std::span<const double> v) {
  if (v.size() != shape_.num_parameters()) {
    throw std::invalid_argument(fmt::format("momentum velocity of {} values for a network of {} parameters",
                                            v.size(), shape_.num_parameters()));
  }
  for (const double x : v) {
    if (!std::isfinite(x)) throw std::invalid_argument("momentum velocity has a non-finite value");
  }
  std::size_t k = 0;
  for (std::size_t l = 0; l < velocity_.weights.size(); ++l) {
    Eigen::MatrixXd& w = velocity_.weights[l];
    for (Eigen::Index j = 0; j < w.rows(); ++j) {
      for (Eigen::Index i = 0; i < w.cols(); ++i) w(j, i) = v[k++];
    }
    for (Eigen::Index j = 0; j < velocity_.biases[l].size(); ++j) velocity_.biases[l][j] = v[k++];
  }
}

void Backprop::check(const Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                     const Eigen::Ref<const RowMatrix>& targets,
                     const Eigen::Ref<const RowMatrix>& mask) const {
  if (!(mlp.shape() == shape_)) {
    throw std::invalid_argument(fmt::format("backprop set up for {} used on {}", shape_.describe(),
                                            mlp.shape().describe()));
  }
  if (inputs.rows() < 1) throw std::invalid_argument("backprop: no samples");
  if (inputs.cols() != shape_.inputs || targets.rows() != inputs.rows() ||
      targets.cols() != shape_.outputs) {
    throw std::invalid_argument(
        fmt::format("backprop: inputs {}x{} and targets {}x{} do not fit network {}", inputs.rows(),
                    inputs.cols(), targets.rows(), targets.cols(), shape_.describe()));
  }
  if (mask.size() != 0 && (mask.rows() != targets.rows() || mask.cols() != targets.cols())) {
    throw std::invalid_argument(fmt::format("backprop: mask {}x{} is not shaped like targets {}x{}",
                                            mask.rows(), mask.cols(), targets.rows(),
                                            targets.cols()));
  }
}

template <class T, class NetT>
double Backprop::chunk_gradients(const NetT& net, const Eigen::Ref<const RowMatrix>& inputs,
                                 const Eigen::Ref<const RowMatrix>& targets,
                                 const Eigen::Ref<const RowMatrix>& mask, Buffers<T>& w,
                                 Gradients& out) const {
  const std::size_t layers = w.delta.size();
  const Eigen::Index n = inputs.rows();
  const T c = static_cast<T>(shape_.c);
  forward_layers(net, inputs, layers, c, w.act);
  const Mat<T>& y = w.act[layers];

  // Output layer: dL/dy = m (y - t) / N; the 1/N is applied when the chunks are added.
  Mat<T>& d_out = w.delta[layers - 1];
  d_out.resize(n, shape_.outputs);
  double loss_sum = 0.0;
  if constexpr (std::is_same_v<T, double>) {
    d_out = y - targets;
    if (mask.size() != 0) d_out.array() *= mask.array();
    loss_sum = (d_out.array() * (y - targets).array()).sum();
  } else {
    w.targets = targets.template cast<T>();
    d_out = y - w.targets;
    if (mask.size() != 0) {
      w.mask = mask.template cast<T>();
      d_out.array() *= w.mask.array();
    }
    loss_sum = (d_out.array() * (y - w.targets).array()).template cast<double>().sum();
  }
  if (shape_.output == OutputActivation::kSigmoid) {
    // d phi / dh = c phi (1 - phi) for phi = 1 / (1 + exp(-c h)).
    d_out.array() *= c * y.array() * (T(1) - y.array());
  }
  backward_from(net, w.act, w.delta, layers - 1, c, weight_sums<T>(w, out), bias_sums<T>(w, out),
                w.transposed);
  widen_sums<T>(w, out);
  return loss_sum;
}

template <class T, class NetT>
double Backprop::chunk_gradients_one_hot(const NetT& net, const Eigen::Ref<const RowMatrix>& inputs,
                                         std::span<const Eigen::Index> action,
                                         const Eigen::Ref<const Eigen::VectorXd>& taken,
                                         Buffers<T>& w, Gradients& out) const {
  const std::size_t top = w.delta.size() - 1;  // the output layer
  const Eigen::Index n = inputs.rows();
  const T c = static_cast<T>(shape_.c);

  // The hidden layers with Mlp::forward's expressions (so the same bits), not the output.
  forward_layers(net, inputs, top, c, w.act);
  const std::vector<Mat<T>>& act = w.act;

  // The output layer, one output k_i = action[i] per row: w_taken.row(i) = W.row(k_i),
  // gathered column by column (both are column-major), and h_i = w_taken.row(i) . a.row(i)
  // + b_k, the products summed over the hidden neurons in order.
  const Mat<T>& wout = net.weights[top];
  const Vec<T>& bout = net.biases[top];
  const Mat<T>& a = act[top];
  const Eigen::Index hidden = a.cols();
  Mat<T>& wt = w.w_taken;
  wt.resize(n, hidden);
  Vec<T>& d = w.d_taken;
  d.resize(n);
  d.setZero();
  for (Eigen::Index j = 0; j < hidden; ++j) {
    const T* wj = wout.col(j).data();
    T* tj = wt.col(j).data();
    const T* aj = a.col(j).data();
    for (Eigen::Index i = 0; i < n; ++i) tj[i] = wj[action[static_cast<std::size_t>(i)]];
    for (Eigen::Index i = 0; i < n; ++i) d[i] += tj[i] * aj[i];
  }
  // y, the error e = y - t (times the mask's 1), the loss term e^2 and dL/dh = e phi'(h): the
  // dense path's expressions for the one output.
  const bool sigmoid = shape_.output == OutputActivation::kSigmoid;
  double loss_sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    T y = d[i] + bout[action[static_cast<std::size_t>(i)]];
    if (sigmoid) y = T(1) / (T(1) + exp_of(-c * y));
    const T e = y - static_cast<T>(taken[i]);
    loss_sum += static_cast<double>(e * e);
    // d phi / dh = c phi (1 - phi) for phi = 1 / (1 + exp(-c h)).
    d[i] = sigmoid ? e * (c * y * (T(1) - y)) : e;
  }
  // The gradient rows of the trained outputs (the others stay zero), the rows added in order.
  std::vector<Mat<T>>& gws = weight_sums<T>(w, out);
  std::vector<Vec<T>>& gbs = bias_sums<T>(w, out);
  Mat<T>& gw = gws[top];
  Vec<T>& gb = gbs[top];
  gw.setZero(wout.rows(), wout.cols());
  gb.setZero(bout.size());
  for (Eigen::Index j = 0; j < hidden; ++j) {
    T* gj = gw.col(j).data();
    const T* aj = a.col(j).data();
    for (Eigen::Index i = 0; i < n; ++i) gj[action[static_cast<std::size_t>(i)]] += d[i] * aj[i];
  }
  for (Eigen::Index i = 0; i < n; ++i) gb[action[static_cast<std::size_t>(i)]] += d[i];
  if (top > 0) {
    // The last hidden layer's delta: d_i times the trained output's weight row, times phi'.
    Mat<T>& d_prev = w.delta[top - 1];
    d_prev.resize(n, hidden);
    d_prev = (wt.array().colwise() * d.array()).matrix();
    d_prev.array() *= c * a.array() * (T(1) - a.array());
    backward_from(net, act, w.delta, top - 1, c, gws, gbs, w.transposed);
  }
  widen_sums<T>(w, out);
  return loss_sum;
}

void Backprop::round_network(const Mlp& mlp) {
  const std::size_t layers = grad_.weights.size();
  weights32_.resize(layers);
  biases32_.resize(layers);
  for (std::size_t l = 0; l < layers; ++l) {
    weights32_[l] = mlp.weights(static_cast<int>(l)).cast<float>();
    biases32_[l] = mlp.biases(static_cast<int>(l)).cast<float>();
  }
}

template <class ChunkFn>
double Backprop::over_chunks(Eigen::Index n, ChunkFn&& chunk_fn) {
  const int chunks = static_cast<int>((n + kChunkRows - 1) / kChunkRows);
  if (static_cast<int>(partial_.size()) < chunks) {
    partial_.resize(static_cast<std::size_t>(chunks), grad_);
    partial_loss_.resize(static_cast<std::size_t>(chunks));
  }
  auto one = [&](int chunk, int worker) {
    const Eigen::Index first = chunk * kChunkRows;
    const Eigen::Index rows = std::min(kChunkRows, n - first);
    partial_loss_[static_cast<std::size_t>(chunk)] =
        chunk_fn(first, rows, workers_[static_cast<std::size_t>(worker)],
                 partial_[static_cast<std::size_t>(chunk)]);
  };
  if (pool_ != nullptr && pool_->size() > 1 && chunks > 1) {
    pool_->parallel_for(chunks, one);
  } else {
    for (int k = 0; k < chunks; ++k) one(k, 0);
  }
  // The chunks in order: the same sums whichever worker computed which chunk.
  const double inv_n = 1.0 / static_cast<double>(n);
  double loss_sum = 0.0;
  for (std::size_t l = 0; l < grad_.weights.size(); ++l) {
    grad_.weights[l] = partial_[0].weights[l];
    grad_.biases[l] = partial_[0].biases[l];
    for (int k = 1; k < chunks; ++k) {
      grad_.weights[l] += partial_[static_cast<std::size_t>(k)].weights[l];
      grad_.biases[l] += partial_[static_cast<std::size_t>(k)].biases[l];
    }
    grad_.weights[l] *= inv_n;
    grad_.biases[l] *= inv_n;
  }
  for (int k = 0; k < chunks; ++k) loss_sum += partial_loss_[static_cast<std::size_t>(k)];
  return 0.5 * inv_n * loss_sum;
}

double Backprop::dense_gradients(const Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                                 const Eigen::Ref<const RowMatrix>& targets,
                                 const Eigen::Ref<const RowMatrix>& mask) {
  const bool masked = mask.size() != 0;
  const Net<double> net64{mlp.all_weights(), mlp.all_biases(), mlp.scaling(), shape_.output};
  const bool f32 = precision_ == Precision::kFloat32;
  if (f32) round_network(mlp);
  const Net<float> net32{weights32_, biases32_, mlp.scaling(), shape_.output};
  return over_chunks(inputs.rows(), [&](Eigen::Index first, Eigen::Index rows, ChunkWorkspace& w,
                                        Gradients& out) {
    const auto m = masked ? mask.middleRows(first, rows) : mask.topRows(0);
    const auto x = inputs.middleRows(first, rows);
    const auto t = targets.middleRows(first, rows);
    return f32 ? chunk_gradients(net32, x, t, m, w.f32, out)
               : chunk_gradients(net64, x, t, m, w.f64, out);
  });
}

double Backprop::dense_gradients_of_rows(const Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                                         const Eigen::Ref<const RowMatrix>& targets,
                                         std::span<const int> rows) {
  const Net<double> net64{mlp.all_weights(), mlp.all_biases(), mlp.scaling(), shape_.output};
  const bool f32 = precision_ == Precision::kFloat32;
  if (f32) round_network(mlp);
  const Net<float> net32{weights32_, biases32_, mlp.scaling(), shape_.output};
  const auto none = no_mask();
  return over_chunks(static_cast<Eigen::Index>(rows.size()),
                     [&](Eigen::Index first, Eigen::Index count, ChunkWorkspace& w, Gradients& out) {
                       w.inputs.resize(count, inputs.cols());
                       w.targets.resize(count, targets.cols());
                       for (Eigen::Index k = 0; k < count; ++k) {
                         const Eigen::Index i = rows[static_cast<std::size_t>(first + k)];
                         w.inputs.row(k) = inputs.row(i);
                         w.targets.row(k) = targets.row(i);
                       }
                       return f32 ? chunk_gradients(net32, w.inputs, w.targets, none, w.f32, out)
                                  : chunk_gradients(net64, w.inputs, w.targets, none, w.f64, out);
                     });
}

double Backprop::one_hot_gradients(const Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                                   std::span<const Eigen::Index> action,
                                   const Eigen::Ref<const Eigen::VectorXd>& taken) {
  const Net<double> net64{mlp.all_weights(), mlp.all_biases(), mlp.scaling(), shape_.output};
  const bool f32 = precision_ == Precision::kFloat32;
  if (f32) round_network(mlp);
  const Net<float> net32{weights32_, biases32_, mlp.scaling(), shape_.output};
  return over_chunks(inputs.rows(), [&](Eigen::Index first, Eigen::Index rows, ChunkWorkspace& w,
                                        Gradients& out) {
    const auto x = inputs.middleRows(first, rows);
    const auto a = action.subspan(static_cast<std::size_t>(first), static_cast<std::size_t>(rows));
    const auto t = taken.segment(first, rows);
    return f32 ? chunk_gradients_one_hot(net32, x, a, t, w.f32, out)
               : chunk_gradients_one_hot(net64, x, a, t, w.f64, out);
  });
}

double Backprop::compute_gradients(const Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                                   const Eigen::Ref<const RowMatrix>& targets,
                                   const Eigen::Ref<const RowMatrix>& mask) {
  check(mlp, inputs, targets, mask);
  if (mask.size() != 0 && one_hot_rows(targets, mask, columns_, action_, taken_)) {
    return one_hot_gradients(mlp, inputs, action_, taken_);
  }
  return dense_gradients(mlp, inputs, targets, mask);
}

void Backprop::apply(Mlp& mlp, double eta) {
  for (std::size_t l = 0; l < grad_.weights.size(); ++l) {
    const int li = static_cast<int>(l);
    if (momentum_ > 0.0) {
      velocity_.weights[l] = momentum_ * velocity_.weights[l] - eta * grad_.weights[l];
      velocity_.biases[l] = momentum_ * velocity_.biases[l] - eta * grad_.biases[l];
      mlp.weights(li) += velocity_.weights[l];
      mlp.biases(li) += velocity_.biases[l];
    } else {
      mlp.weights(li) -= eta * grad_.weights[l];
      mlp.biases(li) -= eta * grad_.biases[l];
    }
  }
}

double Backprop::batch_update(Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                              const Eigen::Ref<const RowMatrix>& targets,
                              const Eigen::Ref<const RowMatrix>& mask, double eta) {
  const double loss = compute_gradients(mlp, inputs, targets, mask);
  apply(mlp, eta);
  return loss;
}

double Backprop::sequential_epoch(Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                                  const Eigen::Ref<const RowMatrix>& targets,
                                  const Eigen::Ref<const RowMatrix>& mask, double eta,
                                  std::span<const int> order) {
  check(mlp, inputs, targets, mask);
  const Eigen::Index n = inputs.rows();
  if (!order.empty() && static_cast<Eigen::Index>(order.size()) != n) {
    throw std::invalid_argument(
        fmt::format("sequential_epoch: order has {} entries for {} samples", order.size(), n));
  }
  const bool masked = mask.size() != 0;
  double sum = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index i = order.empty() ? k : order[static_cast<std::size_t>(k)];
    if (i < 0 || i >= n) throw std::out_of_range(fmt::format("sequential_epoch: sample {}", i));
    // Rows of a row-major matrix are contiguous: these blocks bind to Ref without a copy.
    const auto m = masked ? mask.middleRows(i, 1) : mask.topRows(0);
    sum += compute_gradients(mlp, inputs.middleRows(i, 1), targets.middleRows(i, 1), m);
    apply(mlp, eta);
  }
  return sum / static_cast<double>(n);
}

double Backprop::minibatch_epoch(Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                                 const Eigen::Ref<const RowMatrix>& targets,
                                 const Eigen::Ref<const RowMatrix>& mask, double eta, int batch,
                                 bool one_hot) {
  const Eigen::Index n = inputs.rows();
  const bool masked = mask.size() != 0;
  double weighted = 0.0;
  for (Eigen::Index start = 0; start < n; start += batch) {
    const Eigen::Index b = std::min<Eigen::Index>(batch, n - start);
    double loss = 0.0;
    if (one_hot) {
      // Every mask row one-hot (train() found action_ and taken_): gather only the inputs,
      // the actions and their targets, not the |A|-wide target and mask rows.
      batch_inputs_.resize(b, inputs.cols());
      batch_action_.resize(static_cast<std::size_t>(b));
      batch_taken_.resize(b);
      for (Eigen::Index k = 0; k < b; ++k) {
        const auto i = static_cast<std::size_t>(order_[static_cast<std::size_t>(start + k)]);
        batch_inputs_.row(k) = inputs.row(static_cast<Eigen::Index>(i));
        batch_action_[static_cast<std::size_t>(k)] = action_[i];
        batch_taken_[k] = taken_[static_cast<Eigen::Index>(i)];
      }
      loss = one_hot_gradients(mlp, batch_inputs_, batch_action_, batch_taken_);
      apply(mlp, eta);
    } else if (!masked) {
      // The chunks gather their own rows, on the pool's threads.
      loss = dense_gradients_of_rows(
          mlp, inputs, targets,
          std::span<const int>(order_).subspan(static_cast<std::size_t>(start), static_cast<std::size_t>(b)));
      apply(mlp, eta);
    } else {
      batch_inputs_.resize(b, inputs.cols());
      batch_targets_.resize(b, targets.cols());
      batch_mask_.resize(b, mask.cols());
      for (Eigen::Index k = 0; k < b; ++k) {
        const Eigen::Index i = order_[static_cast<std::size_t>(start + k)];
        batch_inputs_.row(k) = inputs.row(i);
        batch_targets_.row(k) = targets.row(i);
        batch_mask_.row(k) = mask.row(i);
      }
      loss = batch_update(mlp, batch_inputs_, batch_targets_, batch_mask_, eta);
    }
    weighted += loss * static_cast<double>(b);
  }
  return weighted / static_cast<double>(n);
}

double Backprop::train(Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                       const Eigen::Ref<const RowMatrix>& targets,
                       const Eigen::Ref<const RowMatrix>& mask, const BackpropConfig& config,
                       double eta, Rng& rng) {
  config.validate();
  check(mlp, inputs, targets, mask);
  momentum_ = config.momentum;
  precision_ = config.precision;
  const Eigen::Index n = inputs.rows();
  const bool full_batch =
      config.mode == BackpropMode::kBatch && (config.minibatch == 0 || config.minibatch >= n);
  // Batch mode looks at the mask once for all epochs; sequential steps look at their row.
  const bool one_hot = config.mode == BackpropMode::kBatch && mask.size() != 0 &&
                       one_hot_rows(targets, mask, columns_, action_, taken_);
  if (!full_batch) {
    order_.resize(static_cast<std::size_t>(n));
    std::iota(order_.begin(), order_.end(), 0);
  }
  double loss = 0.0;
  for (int e = 0; e < config.epochs; ++e) {
    if (full_batch) {
      if (one_hot) {
        loss = one_hot_gradients(mlp, inputs, action_, taken_);
        apply(mlp, eta);
      } else {
        loss = batch_update(mlp, inputs, targets, mask, eta);
      }
      continue;
    }
    if (config.shuffle) {
      // Fisher-Yates with rl::Rng: the same permutation on every platform.
      for (std::size_t i = order_.size(); i > 1; --i) {
        const std::size_t j = rng.below(static_cast<std::uint64_t>(i));
        std::swap(order_[i - 1], order_[j]);
      }
    }
    loss = config.mode == BackpropMode::kSequential
               ? sequential_epoch(mlp, inputs, targets, mask, eta, order_)
               : minibatch_epoch(mlp, inputs, targets, mask, eta, config.minibatch, one_hot);
  }
  return loss;
}

}  // namespace sslrl::rl
