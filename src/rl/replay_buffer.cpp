#include "rl/replay_buffer.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace sslrl::rl {

ReplayBuffer::ReplayBuffer(int capacity, int features, int outputs, bool masked)
    : capacity_(capacity), masked_(masked) {
  if (capacity < 1 || features < 1 || outputs < 1) {
    throw std::invalid_argument(
        fmt::format("replay buffer: capacity {}, features {}, outputs {}: all must be >= 1",
                    capacity, features, outputs));
  }
  inputs_.resize(capacity, features);
  targets_.resize(capacity, outputs);
  if (masked_) mask_.resize(capacity, outputs);
}

void ReplayBuffer::add(std::span<const double> features, std::span<const double> targets,
                       std::span<const double> mask) {
  if (static_cast<Eigen::Index>(features.size()) != inputs_.cols() ||
      static_cast<Eigen::Index>(targets.size()) != targets_.cols() ||
      (masked_ && static_cast<Eigen::Index>(mask.size()) != mask_.cols())) {
    throw std::invalid_argument(
        fmt::format("replay buffer of {} features, {} outputs{}: got a sample with {}, {}, mask {}",
                    inputs_.cols(), targets_.cols(), masked_ ? ", masked" : "", features.size(),
                    targets.size(), mask.size()));
  }
  const auto f = static_cast<Eigen::Index>(features.size());
  const auto o = static_cast<Eigen::Index>(targets.size());
  inputs_.row(next_) = Eigen::Map<const Eigen::RowVectorXd>(features.data(), f);
  targets_.row(next_) = Eigen::Map<const Eigen::RowVectorXd>(targets.data(), o);
  if (masked_) mask_.row(next_) = Eigen::Map<const Eigen::RowVectorXd>(mask.data(), o);
  next_ = next_ + 1 == capacity_ ? 0 : next_ + 1;
  if (size_ < capacity_) ++size_;
  ++total_;
}

void ReplayBuffer::clear() {
  size_ = 0;
  next_ = 0;
  total_ = 0;
}

}  // namespace sslrl::rl
