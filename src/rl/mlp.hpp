#pragma once
// Multi-layer perceptron (thesis section 2.3): an input layer, any number of hidden layers
// with the logistic sigmoid 1 / (1 + exp(-c h)) (eq. 2.40, c the shape parameter), and an
// output layer that is either the same sigmoid or linear (identity), with any number of
// outputs (1 for V(s), |A| for Q(s, .)).
//
// Layout. Layer l (0-based, layer 0 reads the inputs) has a weight matrix W_l of shape
// (neurons of layer l) x (neurons of layer l-1, or inputs for l = 0) and a bias vector b_l:
// row j of W_l holds the weights into neuron j, as the thesis' Appendix B tables do. Inputs
// are batches with one sample per row; the forward pass is
//   A_0 = (X - offset^T) .* scale^T                   (feature scaling, part of the model)
//   A_{l+1} = phi_l(A_l W_l^T + 1 b_l^T)
// with phi_l the sigmoid for hidden layers and the output activation for the last one.
//
// Parameters in flat order (get/set_parameters, model files, gradients): layer by layer, W_l
// row-major (neuron by neuron), then b_l.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sslrl::rl {

// Row-major dynamic matrix: sample buffers store one sample per contiguous row.
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

enum class OutputActivation {
  kSigmoid,  // 1 / (1 + exp(-c h)), same c as the hidden layers; outputs in (0, 1)
  kLinear,   // identity; outputs unbounded
};
std::string_view to_string(OutputActivation a);
// Accepts "sigmoid" and "linear"; throws std::invalid_argument otherwise.
OutputActivation parse_output_activation(std::string_view name);

struct MlpShape {
  int inputs = 1;
  std::vector<int> hidden = {10};  // neurons per hidden layer, input side first; may be empty
  int outputs = 1;
  double c = 1.0;  // sigmoid shape parameter (thesis eq. 2.40), > 0
  OutputActivation output = OutputActivation::kLinear;

  // inputs, hidden..., outputs.
  std::vector<int> layer_sizes() const;
  // "8-20-1, sigmoid c=1, linear output": for messages and file headers.
  std::string describe() const;
  std::size_t num_parameters() const;
  // Throws std::invalid_argument naming the bad field and the allowed range.
  void validate() const;
  bool operator==(const MlpShape&) const = default;
};

// Per-input affine map applied before the first layer: x' = (x - offset) * scale. Part of the
// model (saved with it) so that a learned network is used with the scaling it was trained
// with. Typical use: from_ranges() maps each feature's physical range (m, rad, m/s) to [-1, 1].
struct FeatureScaling {
  Eigen::VectorXd offset;
  Eigen::VectorXd scale;

  static FeatureScaling identity(int inputs);
  // Maps [lo_i, hi_i] to [-1, 1]; needs hi_i > lo_i.
  static FeatureScaling from_ranges(std::span<const double> lo, std::span<const double> hi);
  // Throws std::invalid_argument unless both vectors have `inputs` finite entries.
  void validate(int inputs) const;
  bool operator==(const FeatureScaling& o) const {
    return offset.size() == o.offset.size() && scale.size() == o.scale.size() &&
           offset == o.offset && scale == o.scale;
  }
};

class Mlp;

// Activations of every layer for one batch size. Reusing a workspace makes the forward pass
// allocation-free after the first call at a given batch size (Eigen keeps storage when a
// matrix is resized to its current size). One workspace per thread: Mlp itself is immutable
// during a forward pass, so one network can be shared by many threads.
class MlpWorkspace {
 public:
  // Activations: [0] the scaled inputs, [l + 1] the output of layer l (the last is the output).
  const std::vector<Eigen::MatrixXd>& activations() const { return act_; }

 private:
  friend class Mlp;
  void prepare(const Mlp& mlp, Eigen::Index rows);
  std::vector<Eigen::MatrixXd> act_;
};

class Mlp {
 public:
  // An empty network (no layers); only useful as a placeholder to assign to.
  Mlp() = default;
  // Weights and biases of layer l drawn uniformly from [-1/sqrt(fan_in), +1/sqrt(fan_in)]
  // (fan_in = inputs of layer l), in flat parameter order, from rl::Rng(seed). The bound
  // keeps the initial net input h of every neuron of order 1 for inputs of order 1, so that
  // the sigmoids start in their sensitive range. Feature scaling starts as the identity.
  Mlp(const MlpShape& shape, std::uint64_t seed);
  // All weights and biases zero, identity scaling (for loading).
  static Mlp zeros(const MlpShape& shape);

  const MlpShape& shape() const { return shape_; }
  int num_inputs() const { return shape_.inputs; }
  int num_outputs() const { return shape_.outputs; }
  int num_layers() const { return static_cast<int>(weights_.size()); }  // hidden + output
  std::size_t num_parameters() const { return shape_.num_parameters(); }

  Eigen::MatrixXd& weights(int layer) { return weights_.at(static_cast<std::size_t>(layer)); }
  const Eigen::MatrixXd& weights(int layer) const {
    return weights_.at(static_cast<std::size_t>(layer));
  }
  Eigen::VectorXd& biases(int layer) { return biases_.at(static_cast<std::size_t>(layer)); }
  const Eigen::VectorXd& biases(int layer) const {
    return biases_.at(static_cast<std::size_t>(layer));
  }
  // Every layer's weights and biases, input side first.
  const std::vector<Eigen::MatrixXd>& all_weights() const { return weights_; }
  const std::vector<Eigen::VectorXd>& all_biases() const { return biases_; }
  const FeatureScaling& scaling() const { return scaling_; }
  void set_scaling(FeatureScaling scaling);

  // Flat parameter vector (order in the file comment). `out`/`in` must hold num_parameters().
  void get_parameters(std::span<double> out) const;
  void set_parameters(std::span<const double> in);
  std::vector<double> parameters() const;
  // True if no weight, bias or scaling entry is NaN or infinite.
  bool all_finite() const;

  // Forward pass on a batch (rows = samples, cols = num_inputs()); any Eigen matrix layout.
  // Returns ws' output matrix (rows x num_outputs()), valid until ws is used again.
  template <class Derived>
  const Eigen::MatrixXd& forward(const Eigen::MatrixBase<Derived>& inputs, MlpWorkspace& ws) const {
    check_input_cols(inputs.cols());
    ws.prepare(*this, inputs.rows());
    ws.act_[0].noalias() =
        ((inputs.derived().rowwise() - scaling_.offset.transpose()).array().rowwise() *
         scaling_.scale.transpose().array())
            .matrix();
    propagate(ws);
    return ws.act_.back();
  }
  // Allocating convenience for tests and tools.
  template <class Derived>
  Eigen::MatrixXd forward(const Eigen::MatrixBase<Derived>& inputs) const {
    MlpWorkspace ws;
    return forward(inputs, ws);
  }
  // One sample: returns ws' 1 x num_outputs() output row.
  const Eigen::MatrixXd& forward_one(std::span<const double> x, MlpWorkspace& ws) const;
  // One sample, first output: V(s) for a state-value network.
  double value(std::span<const double> x, MlpWorkspace& ws) const;

  // The logistic sigmoid of eq. 2.40 with this network's c.
  double sigmoid(double h) const;

  bool operator==(const Mlp& o) const;

 private:
  void check_input_cols(Eigen::Index cols) const;
  void propagate(MlpWorkspace& ws) const;

  MlpShape shape_{};
  std::vector<Eigen::MatrixXd> weights_;
  std::vector<Eigen::VectorXd> biases_;
  FeatureScaling scaling_;
};

}  // namespace sslrl::rl
