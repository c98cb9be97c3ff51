#pragma once
// Counts heap allocations made by the whole process (operator new and, where possible,
// malloc, which Eigen calls directly), so tests can check that hot paths do not allocate.
// Under AddressSanitizer or ThreadSanitizer malloc belongs to the sanitizer and is not counted:
// tests that rely on it skip themselves when malloc_counted() is false.

#include <cstdint>

namespace sslrl::rl::testing {

std::uint64_t allocations();
bool malloc_counted();

}  // namespace sslrl::rl::testing
