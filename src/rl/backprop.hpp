#pragma once
// Back-propagation for rl::Mlp with the (masked) mean-squared-error loss, in the thesis' two
// modes: sequential (one update per sample, Algorithm 6) and batch (gradient accumulated over
// all samples, one update, Algorithm 7).
//
// Loss over N samples with targets t, outputs y and per-output mask weights m (0 or 1 in
// practice: Q-learning trains only the output of the action taken):
//   L = 1/(2N) sum_i sum_k m_ik (t_ik - y_ik)^2
// The factor 1/2 makes one sequential step on sample i exactly the thesis' gradient-descent
// rule z <- z + eta [t - y] grad_z y (eq. 2.33 / 2.35, eta the step size). The update is
// z <- z - eta grad_z L (+ optional momentum: v <- mu v - eta g, z <- z + v).

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "rl/mlp.hpp"
#include "rl/rng.hpp"
#include "rl/thread_pool.hpp"

namespace sslrl::rl {

// eta_n = eta0 / (1 + n / tau) with n the number of training episodes so far; tau <= 0 gives
// the constant eta0. The thesis lets the learning rate decay with episodes; the hyperbolic
// form (eta halves after tau episodes) is our choice.
struct LearningRateSchedule {
  double eta0 = 0.1;
  double tau = 0.0;  // episodes
  double at(std::int64_t episodes) const {
    return tau > 0.0 ? eta0 / (1.0 + static_cast<double>(episodes) / tau) : eta0;
  }
};

enum class BackpropMode {
  kSequential,  // Algorithm 6: one update per sample
  kBatch,       // Algorithm 7: one update per (mini-)batch with the mean gradient
};

// The arithmetic of a gradient (our extension; the thesis predates the question).
//  kFloat64: double throughout (the default; every shipped result was trained with it).
//  kFloat32: each chunk's forward and backward pass in float, with the network's weights and
//   biases rounded to float once per gradient and the scaled inputs and targets rounded as a
//   chunk reads them; the chunks' sums are widened and added in double in chunk order, and the
//   weights, the momentum and the update stay double. Twice as many numbers per SSE2 register
//   and a vectorised exp: about half the cost. The results differ from float64's (by about as
//   much as another training seed: docs/performance.md, "float32 back-propagation"), and they
//   are as deterministic: the same bits on any number of threads.
enum class Precision { kFloat64, kFloat32 };
std::string_view to_string(Precision p);
// Accepts "float64" and "float32"; throws std::invalid_argument otherwise.
Precision parse_precision(std::string_view name);

struct BackpropConfig {
  BackpropMode mode = BackpropMode::kBatch;
  // Batch mode only: samples per update; 0 means all samples (Algorithm 7). Our extension.
  int minibatch = 0;
  int epochs = 10;        // passes over the sample set per call of train()
  double momentum = 0.0;  // mu in [0, 1); 0 is plain gradient descent (the thesis' rule)
  // Visit samples in a fresh seeded permutation every epoch (sequential mode and
  // mini-batches; a full batch does not depend on the order except for rounding).
  bool shuffle = true;
  Precision precision = Precision::kFloat64;
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

// dL/dW_l and dL/db_l, shaped like the network's weights and biases.
struct Gradients {
  std::vector<Eigen::MatrixXd> weights;
  std::vector<Eigen::VectorXd> biases;
  // Flat, in Mlp's parameter order.
  std::vector<double> flat() const;
};

// The `mask` argument for "train every output".
inline const RowMatrix& no_mask() {
  static const RowMatrix empty;
  return empty;
}

// Holds the workspaces (activations, deltas, gradients, momentum) for one network shape so
// that repeated training does not allocate once the batch sizes have been seen. One Backprop
// is used by one thread at a time; it may spread a gradient over a ThreadPool.
//
// Determinism on any number of threads: a gradient over N rows is the sum of the gradients of
// fixed chunks of kChunkRows consecutive rows (the last one shorter), each computed by one
// worker, added in chunk order. The chunks do not depend on the pool, so neither do the bits.
//
// One-hot masks (Q-learning: every row trains only the output of its action): when every
// mask row has exactly one nonzero entry and it is 1.0, the gradient skips the outputs the
// mask zeroes: per row only the trained output's net input, delta and weight-row gradient
// (the hidden layers as usual): near the cost of a one-output network rather than |A| times
// the output layer (bench/rl_bench.cpp, BM_Backprop_QMinibatchEpoch). The same loss and
// gradient as the dense masked sums to rounding (the same nonzero terms added in another
// order; the dense path's other terms are exact zeros, except that it turns a NaN or inf
// target or output of an untrained output into NaN, which this path never reads), and the
// same chunks, so still the same bits on any number of threads. Any other mask (a 0.5, two 1s, a row of
// zeros) takes the dense path. compute_gradients() looks at all its rows (so does every
// sequential step and every mini-batch); train() in batch mode looks once at the whole mask
// for all its epochs, and if it is one-hot, mini-batches gather only each row's action and
// target instead of the |A|-wide target and mask rows.
class Backprop {
 public:
  static constexpr Eigen::Index kChunkRows = 64;

  explicit Backprop(const MlpShape& shape);

  // Gradients from now on spread their chunks over `pool` (nullptr: the calling thread alone;
  // the same results either way). The pool must outlive its use here.
  void set_thread_pool(ThreadPool* pool);

  // Mean loss L over the rows and its gradient (stored in gradients()). `mask` is either
  // empty (0 x 0: every output counts) or shaped like `targets` (one-hot: see above).
  double compute_gradients(const Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                           const Eigen::Ref<const RowMatrix>& targets,
                           const Eigen::Ref<const RowMatrix>& mask);
  const Gradients& gradients() const { return grad_; }

  // Algorithm 7 on the given rows: one update with the mean gradient. Returns L before it.
  double batch_update(Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                      const Eigen::Ref<const RowMatrix>& targets,
                      const Eigen::Ref<const RowMatrix>& mask, double eta);
  // Algorithm 6: one update per sample, samples in `order` (all rows in stored order when
  // empty). Returns the mean of the per-sample losses, each measured before its update.
  double sequential_epoch(Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                          const Eigen::Ref<const RowMatrix>& targets,
                          const Eigen::Ref<const RowMatrix>& mask, double eta,
                          std::span<const int> order = {});
  // config.epochs passes in config.mode; `rng` draws the shuffles. Returns the mean loss of
  // the last epoch (measured during it, before the updates it made).
  double train(Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
               const Eigen::Ref<const RowMatrix>& targets, const Eigen::Ref<const RowMatrix>& mask,
               const BackpropConfig& config, double eta, Rng& rng);

  // Forgets the momentum velocity.
  void reset_momentum();
  // The momentum velocity v, flat in Mlp's parameter order: it carries over from one train()
  // to the next, so a checkpoint keeps it (rl::LearnerState). set_velocity throws
  // std::invalid_argument unless it gets num_parameters() finite values.
  std::vector<double> velocity() const { return velocity_.flat(); }
  void set_velocity(std::span<const double> v);
  double momentum() const { return momentum_; }
  void set_momentum(double mu) { momentum_ = mu; }
  // The arithmetic of every gradient from now on; train() sets it from its config.
  Precision precision() const { return precision_; }
  void set_precision(Precision p) { precision_ = p; }

 private:
  void check(const Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
             const Eigen::Ref<const RowMatrix>& targets,
             const Eigen::Ref<const RowMatrix>& mask) const;
  void apply(Mlp& mlp, double eta);
  // `one_hot`: every row of `mask` is one-hot, action_ and taken_ hold its actions and
  // targets (train() looked), so the batches need only those.
  double minibatch_epoch(Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                         const Eigen::Ref<const RowMatrix>& targets,
                         const Eigen::Ref<const RowMatrix>& mask, double eta, int batch,
                         bool one_hot);

  // One worker's buffers for a chunk, in one precision: activations ([0] the scaled inputs,
  // [l + 1] the output of layer l) and dL/d(net input) per layer; the one-hot path's weight
  // row of each row's trained output and that output's dL/dh per row; in float, the targets
  // and mask rounded, and the chunk's gradient sums before they are widened to double.
  template <class T>
  struct Buffers {
    std::vector<Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>> act, delta;
    Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> w_taken, targets, mask;
    Eigen::Matrix<T, Eigen::Dynamic, 1> d_taken;
    std::vector<Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>> gw;
    std::vector<Eigen::Matrix<T, Eigen::Dynamic, 1>> gb;
    std::vector<double> transposed;  // rl::product_atb's copy of a delta
  };
  struct ChunkWorkspace {
    Buffers<double> f64;
    Buffers<float> f32;
    RowMatrix inputs, targets;  // the chunk's rows of an unmasked mini-batch, gathered here
  };
  // Runs chunk_fn(first row, rows, workspace, gradients) -> sum of loss terms on every chunk
  // (over the pool), then adds the chunks in order into grad_ / n. Returns the mean loss L.
  template <class ChunkFn>
  double over_chunks(Eigen::Index n, ChunkFn&& chunk_fn);
  // The mean loss and gradient, every output of a row weighted by its mask entry (the dense
  // path), or only the output action[i] of row i with target taken[i] (the one-hot path).
  double dense_gradients(const Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                         const Eigen::Ref<const RowMatrix>& targets,
                         const Eigen::Ref<const RowMatrix>& mask);
  // dense_gradients() of rows[0], rows[1], ... of unmasked samples, each chunk's rows gathered
  // by the worker that computes it (a mini-batch's gather is then on all threads).
  double dense_gradients_of_rows(const Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                                 const Eigen::Ref<const RowMatrix>& targets,
                                 std::span<const int> rows);
  double one_hot_gradients(const Mlp& mlp, const Eigen::Ref<const RowMatrix>& inputs,
                           std::span<const Eigen::Index> action,
                           const Eigen::Ref<const Eigen::VectorXd>& taken);
  // Sums (not means) over the chunk's rows into `out`; return sum m (y - t)^2. `Net` is the
  // network in the chunk's precision (backprop.cpp).
  template <class T, class Net>
  double chunk_gradients(const Net& net, const Eigen::Ref<const RowMatrix>& inputs,
                         const Eigen::Ref<const RowMatrix>& targets, const Eigen::Ref<const RowMatrix>& mask,
                         Buffers<T>& w, Gradients& out) const;
  // The same sums for rows that each train one output (Q-learning's samples): the hidden
  // layers as the dense path computes them, then per row only the trained output: its net
  // input (its weight row . the last hidden layer + its bias), its delta, its weight row's and
  // bias' gradient, and the last hidden layer's delta = delta * that weight row. The other
  // outputs' terms are exact zeros in the dense sums, so the results are the dense path's to
  // rounding (the same terms, added in another order).
  template <class T, class Net>
  double chunk_gradients_one_hot(const Net& net, const Eigen::Ref<const RowMatrix>& inputs,
                                 std::span<const Eigen::Index> action,
                                 const Eigen::Ref<const Eigen::VectorXd>& taken,
                                 Buffers<T>& w, Gradients& out) const;
  // Rounds the network's weights and biases into weights32_ / biases32_ (float32).
  void round_network(const Mlp& mlp);

  MlpShape shape_;
  ThreadPool* pool_ = nullptr;
  std::vector<ChunkWorkspace> workers_;  // one per pool worker
  std::vector<Gradients> partial_;       // one per chunk, reused
  std::vector<double> partial_loss_;
  Gradients grad_;
  Gradients velocity_;
  double momentum_ = 0.0;
  Precision precision_ = Precision::kFloat64;
  std::vector<Eigen::MatrixXf> weights32_;
  std::vector<Eigen::VectorXf> biases32_;
  std::vector<int> order_;
  RowMatrix batch_inputs_, batch_targets_, batch_mask_;
  // A one-hot mask's actions (the column of each row's 1) and their targets: of the rows
  // compute_gradients() or train() was given, and of the current mini-batch.
  std::vector<Eigen::Index> action_, batch_action_;
  Eigen::VectorXd taken_, batch_taken_;
  Eigen::RowVectorXd columns_;  // 0, 1, ..., outputs - 1: finds a one-hot row's 1
};

}  // namespace sslrl::rl
