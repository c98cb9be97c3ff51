#include "dist/cluster.hpp"

#include <fmt/format.h>

#include <climits>
#include <cstdlib>
#include <stdexcept>

#ifdef SSLRL_HAVE_MPI
#include <mpi.h>
#endif

namespace sslrl::dist {

namespace {

int env_int(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return -1;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return (*end == '\0' && n >= 0 && n < INT_MAX) ? static_cast<int>(n) : -1;
}

#ifdef SSLRL_HAVE_MPI
void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    char text[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, text, &len);
    throw std::runtime_error(fmt::format("MPI: {} failed: {}", what, std::string(text, static_cast<std::size_t>(len))));
  }
}

// Messages longer than INT_MAX bytes go in pieces.
constexpr std::size_t kPiece = std::size_t{1} << 30;
#endif

}  // namespace

int Cluster::launcher_size() {
  // Open MPI's mpirun, then PMIx / PMI launchers (Slurm's srun, MPICH's hydra).
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE", "SLURM_NTASKS"}) {
    if (const int n = env_int(name); n >= 1) return n;
  }
  if (env_int("PMIX_RANK") >= 0 || env_int("PMI_RANK") >= 0) return 1;  // a launcher, size unknown
  return 0;
}

Cluster::Cluster() {
  const int launched = launcher_size();
  if (launched == 0) return;
#ifdef SSLRL_HAVE_MPI
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  mpi_ = true;
  check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
  // Errors come back as codes (check() turns them into exceptions) instead of ending the
  // process without a word.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
#else
  if (launched > 1) {
    throw std::runtime_error(fmt::format(
        "started by an MPI launcher with {} ranks, but this sslrl was built without MPI: install libopenmpi-dev "
        "(scripts/install-deps.sh) and rebuild, or run without mpirun",
        launched));
  }
#endif
}

Cluster::~Cluster() {
#ifdef SSLRL_HAVE_MPI
  if (mpi_) {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
  }
#endif
}

const Cluster& Cluster::world() {
  static const Cluster cluster;
  return cluster;
}

std::vector<std::vector<std::uint8_t>> Cluster::gather_to_root(std::vector<std::uint8_t> bytes) const {
  std::vector<std::vector<std::uint8_t>> out;
  if (size_ == 1) {
    out.push_back(std::move(bytes));
    return out;
  }
#ifdef SSLRL_HAVE_MPI
  // Sizes first, then each rank's bytes in pieces of at most kPiece.
  const auto n = static_cast<unsigned long long>(bytes.size());
  std::vector<unsigned long long> sizes(rank_ == 0 ? static_cast<std::size_t>(size_) : 0);
  check(MPI_Gather(&n, 1, MPI_UNSIGNED_LONG_LONG, sizes.data(), 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD),
        "MPI_Gather");
  constexpr int kTag = 17;
  if (rank_ != 0) {
    for (std::size_t at = 0; at < bytes.size(); at += kPiece) {
      const auto len = static_cast<int>(std::min(kPiece, bytes.size() - at));
      check(MPI_Send(bytes.data() + at, len, MPI_BYTE, 0, kTag, MPI_COMM_WORLD), "MPI_Send");
    }
    return out;
  }
  out.resize(static_cast<std::size_t>(size_));
  out[0] = std::move(bytes);
  for (int r = 1; r < size_; ++r) {
    std::vector<std::uint8_t>& b = out[static_cast<std::size_t>(r)];
    b.resize(static_cast<std::size_t>(sizes[static_cast<std::size_t>(r)]));
    for (std::size_t at = 0; at < b.size(); at += kPiece) {
      const auto len = static_cast<int>(std::min(kPiece, b.size() - at));
      check(MPI_Recv(b.data() + at, len, MPI_BYTE, r, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    }
  }
#endif
  return out;
}

void Cluster::broadcast(std::vector<std::uint8_t>& bytes) const {
  if (size_ == 1 || bytes.size() > SIZE_MAX - 1) return;
#ifdef SSLRL_HAVE_MPI
  auto n = static_cast<unsigned long long>(bytes.size());
  check(MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
  bytes.resize(static_cast<std::size_t>(n));
  for (std::size_t at = 0; at < bytes.size(); at += kPiece) {
    const auto len = static_cast<int>(std::min(kPiece, bytes.size() - at));
    check(MPI_Bcast(bytes.data() + at, len, MPI_BYTE, 0, MPI_COMM_WORLD), "MPI_Bcast");
  }
#endif
}

void Cluster::abort(int code) const {
#ifdef SSLRL_HAVE_MPI
  if (mpi_ && size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace sslrl::dist
