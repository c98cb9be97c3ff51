#include "rl/backprop.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>

#include "rl/fast_exp.hpp"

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

// The hidden layers' sigmoid in place, as Mlp::propagate computes it (the same bits).
void sigmoid_in_place(Eigen::MatrixXd& h, double c) {
  double* p = h.data();
  const Eigen::Index n = h.size();
  for (Eigen::Index i = 0; i < n; ++i) p[i] = fast_exp(-c * p[i]);
  for (Eigen::Index i = 0; i < n; ++i) p[i] = 1.0 / (1.0 + p[i]);
}

// Layers top, top - 1, ..., 0 of back-propagation with delta[top] given: each layer's weight
// and bias gradients (sums over the rows) and, below it, the delta of the layer before.
void backward_from(const Mlp& mlp, const std::vector<Eigen::MatrixXd>& act,
                   std::vector<Eigen::MatrixXd>& delta, std::size_t top, double c, Gradients& out) {
  for (std::size_t l = top + 1; l-- > 0;) {
    const Eigen::MatrixXd& d = delta[l];
    out.weights[l].noalias() = d.transpose() * act[l];
    out.biases[l].noalias() = d.colwise().sum().transpose();
    if (l > 0) {
      Eigen::MatrixXd& d_prev = delta[l - 1];
      d_prev.resize(d.rows(), mlp.weights(static_cast<int>(l)).cols());
      d_prev.noalias() = d * mlp.weights(static_cast<int>(l));
      d_prev.array() *= c * act[l].array() * (1.0 - act[l].array());
    }
  }
}

}  // namespace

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
  for (ChunkWorkspace& w : workers_) w.delta.resize(grad_.weights.size());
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

double Backprop::chunk_gradients(const Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                                 const Eigen::Ref<const RowMatrix>& targets,
                                 const Eigen::Ref<const RowMatrix>& mask, ChunkWorkspace& w,
                                 Gradients& out) const {
  const Eigen::MatrixXd& y = mlp.forward(inputs, w.ws);
  const std::size_t layers = w.delta.size();
  const Eigen::Index n = inputs.rows();
  const double c = shape_.c;

  // Output layer: dL/dy = m (y - t) / N; the 1/N is applied when the chunks are added.
  Eigen::MatrixXd& d_out = w.delta[layers - 1];
  d_out.resize(n, shape_.outputs);
  d_out = y - targets;
  if (mask.size() != 0) d_out.array() *= mask.array();
  const double loss_sum = (d_out.array() * (y - targets).array()).sum();
  if (shape_.output == OutputActivation::kSigmoid) {
    // d phi / dh = c phi (1 - phi) for phi = 1 / (1 + exp(-c h)).
    d_out.array() *= c * y.array() * (1.0 - y.array());
  }
  backward_from(mlp, w.ws.activations(), w.delta, layers - 1, c, out);
  return loss_sum;
}

double Backprop::chunk_gradients_one_hot(const Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                                         std::span<const Eigen::Index> action,
                                         const Eigen::Ref<const Eigen::VectorXd>& taken,
                                         ChunkWorkspace& w, Gradients& out) const {
  const std::size_t top = w.delta.size() - 1;  // the output layer
  const Eigen::Index n = inputs.rows();
  const double c = shape_.c;

  // The hidden layers with Mlp::forward's expressions (so the same bits), not the output.
  std::vector<Eigen::MatrixXd>& act = w.act;
  if (act.size() != top + 1) act.resize(top + 1);
  const FeatureScaling& scaling = mlp.scaling();
  act[0].resize(n, shape_.inputs);
  act[0].noalias() = ((inputs.rowwise() - scaling.offset.transpose()).array().rowwise() *
                      scaling.scale.transpose().array())
                         .matrix();
  for (std::size_t l = 0; l < top; ++l) {
    const int li = static_cast<int>(l);
    Eigen::MatrixXd& a = act[l + 1];
    a.resize(n, mlp.weights(li).rows());
    a.noalias() = act[l] * mlp.weights(li).transpose();
    a.rowwise() += mlp.biases(li).transpose();
    sigmoid_in_place(a, c);
  }

  // The output layer, one output k_i = action[i] per row: w_taken.row(i) = W.row(k_i),
  // gathered column by column (both are column-major), and h_i = w_taken.row(i) . a.row(i)
  // + b_k, the products summed over the hidden neurons in order.
  const Eigen::MatrixXd& wout = mlp.weights(static_cast<int>(top));
  const Eigen::VectorXd& bout = mlp.biases(static_cast<int>(top));
  const Eigen::MatrixXd& a = act[top];
  const Eigen::Index hidden = a.cols();
  Eigen::MatrixXd& wt = w.w_taken;
  wt.resize(n, hidden);
  Eigen::VectorXd& d = w.d_taken;
  d.resize(n);
  d.setZero();
  for (Eigen::Index j = 0; j < hidden; ++j) {
    const double* wj = wout.col(j).data();
    double* tj = wt.col(j).data();
    const double* aj = a.col(j).data();
    for (Eigen::Index i = 0; i < n; ++i) tj[i] = wj[action[static_cast<std::size_t>(i)]];
    for (Eigen::Index i = 0; i < n; ++i) d[i] += tj[i] * aj[i];
  }
  // y, the error e = y - t (times the mask's 1), the loss term e^2 and dL/dh = e phi'(h): the
  // dense path's expressions for the one output.
  const bool sigmoid = shape_.output == OutputActivation::kSigmoid;
  double loss_sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double y = d[i] + bout[action[static_cast<std::size_t>(i)]];
    if (sigmoid) y = 1.0 / (1.0 + fast_exp(-c * y));
    const double e = y - taken[i];
    loss_sum += e * e;
    // d phi / dh = c phi (1 - phi) for phi = 1 / (1 + exp(-c h)).
    d[i] = sigmoid ? e * (c * y * (1.0 - y)) : e;
  }
  // The gradient rows of the trained outputs (the others stay zero), the rows added in order.
  Eigen::MatrixXd& gw = out.weights[top];
  Eigen::VectorXd& gb = out.biases[top];
  gw.setZero();
  gb.setZero();
  for (Eigen::Index j = 0; j < hidden; ++j) {
    double* gj = gw.col(j).data();
    const double* aj = a.col(j).data();
    for (Eigen::Index i = 0; i < n; ++i) gj[action[static_cast<std::size_t>(i)]] += d[i] * aj[i];
  }
  for (Eigen::Index i = 0; i < n; ++i) gb[action[static_cast<std::size_t>(i)]] += d[i];
  if (top == 0) return loss_sum;

  // The last hidden layer's delta: d_i times the trained output's weight row, times phi'.
  Eigen::MatrixXd& d_prev = w.delta[top - 1];
  d_prev.resize(n, hidden);
  d_prev = (wt.array().colwise() * d.array()).matrix();
  d_prev.array() *= c * a.array() * (1.0 - a.array());
  backward_from(mlp, act, w.delta, top - 1, c, out);
  return loss_sum;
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
  return over_chunks(inputs.rows(), [&](Eigen::Index first, Eigen::Index rows, ChunkWorkspace& w,
                                        Gradients& out) {
    const auto m = masked ? mask.middleRows(first, rows) : mask.topRows(0);
    return chunk_gradients(mlp, inputs.middleRows(first, rows), targets.middleRows(first, rows), m,
                           w, out);
  });
}

double Backprop::one_hot_gradients(const Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                                   std::span<const Eigen::Index> action,
                                   const Eigen::Ref<const Eigen::VectorXd>& taken) {
  return over_chunks(inputs.rows(), [&](Eigen::Index first, Eigen::Index rows, ChunkWorkspace& w,
                                        Gradients& out) {
    return chunk_gradients_one_hot(
        mlp, inputs.middleRows(first, rows),
        action.subspan(static_cast<std::size_t>(first), static_cast<std::size_t>(rows)),
        taken.segment(first, rows), w, out);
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
    batch_inputs_.resize(b, inputs.cols());
    double loss = 0.0;
    if (one_hot) {
      // Every mask row one-hot (train() found action_ and taken_): gather only the inputs,
      // the actions and their targets, not the |A|-wide target and mask rows.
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
    } else {
      batch_targets_.resize(b, targets.cols());
      if (masked) batch_mask_.resize(b, mask.cols());
      for (Eigen::Index k = 0; k < b; ++k) {
        const Eigen::Index i = order_[static_cast<std::size_t>(start + k)];
        batch_inputs_.row(k) = inputs.row(i);
        batch_targets_.row(k) = targets.row(i);
        if (masked) batch_mask_.row(k) = mask.row(i);
      }
      loss = masked ? batch_update(mlp, batch_inputs_, batch_targets_, batch_mask_, eta)
                    : batch_update(mlp, batch_inputs_, batch_targets_, mask, eta);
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
