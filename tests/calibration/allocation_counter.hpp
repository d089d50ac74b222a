#pragma once
// Count of global operator new calls in the test binary (allocation_counter.cpp
// replaces operator new; kept in its own file so the compiler never sees the
// replacement and its callers together).
#include <cstddef>

namespace railval::calibration::testing {
std::size_t allocation_count();
}
