// Heap allocations made through operator new since the test binary started.
#pragma once

#include <cstddef>

namespace insd::sim::testing {
std::size_t allocation_count();
}  // namespace insd::sim::testing
