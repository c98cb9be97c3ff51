#pragma once
// The processes that share one job (MPI ranks under mpirun; one process otherwise), as rl and
// app need them: rl knows no MPI, dist/ implements this with it. Every call is collective:
// all ranks make it, in the same order.

#include <cstdint>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "common/bytes.hpp"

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

// This rank's share of `items`: items r, r + size, r + 2 size, ... for rank r.
template <class T>
std::vector<T> my_share(const Group& group, std::span<const T> items) {
  std::vector<T> out;
  for (std::size_t i = static_cast<std::size_t>(group.rank()); i < items.size(); i += static_cast<std::size_t>(group.size())) {
    out.push_back(items[i]);
  }
  return out;
}

// Items 0..total-1 dealt out by rank (rank r holds items r, r + size, ...; `own` is this
// rank's share, in order): rank 0 gets all of them back in item order, the others nothing.
// The way the learner and the evaluations split episodes so the result is the same on any
// number of ranks.
template <class T>
std::vector<T> gather_dealt(const Group& group, std::vector<T> own, std::size_t total) {
  static_assert(std::is_trivially_copyable_v<T>);
  const auto size = static_cast<std::size_t>(group.size());
  ByteWriter w;
  w.put_span(std::span<const T>(own));
  const std::vector<std::vector<std::uint8_t>> all = group.gather_to_root(std::move(w.bytes()));
  if (group.rank() != 0) return {};
  std::vector<std::vector<T>> by_rank(size);
  by_rank[0] = std::move(own);
  for (std::size_t r = 1; r < size; ++r) {
    ByteReader in(all[r]);
    by_rank[r] = in.get_vector<T>();
  }
  std::vector<T> out;
  out.reserve(total);
  for (std::size_t i = 0; i < total; ++i) {
    const std::vector<T>& from = by_rank[i % size];
    if (i / size >= from.size()) throw std::runtime_error("a rank sent fewer items than its share");
    out.push_back(from[i / size]);
  }
  return out;
}

}  // namespace sslrl
