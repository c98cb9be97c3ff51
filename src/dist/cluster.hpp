#pragma once
// The MPI job this process belongs to (docs/scaling.md). Started by mpirun or srun, the
// process joins MPI_COMM_WORLD on first use; started any other way (or built without MPI) it
// is a job of one rank and nothing of MPI is touched, so every command runs as without MPI.
//
// Every rank runs the same command line. Only the main thread calls MPI (MPI_THREAD_FUNNELED).
// A rank that fails calls abort(), which ends every rank of the job (MPI_Abort): the others
// never wait for a message that cannot come.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/group.hpp"

namespace sslrl::dist {

class Cluster final : public Group {
 public:
  // The job of this process; MPI is initialised here the first time, when launched by an
  // MPI launcher. Throws std::runtime_error when launched by one in a build without MPI.
  static const Cluster& world();

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::vector<std::uint8_t>> gather_to_root(std::vector<std::uint8_t> bytes) const override;
  void broadcast(std::vector<std::uint8_t>& bytes) const override;
  // Ends the whole job with `code` (after this rank's message is printed by the caller).
  // Without MPI: std::exit(code).
  [[noreturn]] void abort(int code) const;
  // Whether the environment says an MPI launcher started this process (and with how many).
  static int launcher_size();

  ~Cluster() override;

 private:
  Cluster();
  int rank_ = 0;
  int size_ = 1;
  bool mpi_ = false;
};

// Which rank does each of `items`: longest processing time first, each to the rank with the
// least work so far (lowest rank on ties). Deterministic: every rank computes the same plan.
template <class T, class Cost>
std::vector<int> assign_by_cost(const std::vector<T>& items, int ranks, Cost&& cost) {
  std::vector<std::size_t> order(items.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost(items[a]) > cost(items[b]); });
  std::vector<double> load(static_cast<std::size_t>(std::max(1, ranks)), 0.0);
  std::vector<int> owner(items.size(), 0);
  for (const std::size_t i : order) {
    std::size_t best = 0;
    for (std::size_t r = 1; r < load.size(); ++r) {
      if (load[r] < load[best]) best = r;
    }
    owner[i] = static_cast<int>(best);
    load[best] += cost(items[i]);
  }
  return owner;
}

}  // namespace sslrl::dist
