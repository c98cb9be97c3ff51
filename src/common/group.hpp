#pragma once
// The processes that share one job (MPI ranks under mpirun; one process otherwise), as rl and
// app need them: rl knows no MPI, dist/ implements this with it. Every call is collective:
// all ranks make it, in the same order.

#include <cstdint>
#include <vector>

namespace sslrl {

class Group {
 public:
  virtual ~Group() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Every rank's bytes, in rank order, on rank 0 (which passes its own too); an empty list
  // on the other ranks.
  virtual std::vector<std::vector<std::uint8_t>> gather_to_root(std::vector<std::uint8_t> bytes) const = 0;
  // Rank 0's bytes, on every rank.
  virtual void broadcast(std::vector<std::uint8_t>& bytes) const = 0;
};

// A job of one process: gather returns the caller's bytes, broadcast changes nothing.
class SingleProcess final : public Group {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<std::vector<std::uint8_t>> gather_to_root(std::vector<std::uint8_t> bytes) const override {
    std::vector<std::vector<std::uint8_t>> out;
    out.push_back(std::move(bytes));
    return out;
  }
  void broadcast(std::vector<std::uint8_t>&) const override {}
};

}  // namespace sslrl
