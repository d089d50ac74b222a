#pragma once
// Fuzz-only speed fix. fccp's io::LineReader allocates a 48 MiB window with
// new[] for every input; under AddressSanitizer each such allocation and
// free rewrites 6 MiB of shadow memory, which held the fuzzers to ~20 runs/s.
// This replaces the global array new/delete of the fuzz executable: a request
// of exactly that size gets one reused buffer, everything else goes to
// malloc/free (still checked by ASan). Include in exactly one file per fuzzer.

#include <cstdlib>
#include <new>

namespace railval_fuzz {

inline constexpr std::size_t kLineReaderWindow = std::size_t{3}
                                                 << 24;  // 3 * io::LineReader::block_len
inline void* window = nullptr;
inline bool window_in_use = false;

}  // namespace railval_fuzz

void* operator new[](std::size_t size) {
  using namespace railval_fuzz;
  if (size == kLineReaderWindow && !window_in_use) {
    if (window == nullptr) window = std::malloc(size);
    if (window != nullptr) {
      window_in_use = true;
      return window;
    }
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void operator delete[](void* p) noexcept {
  using namespace railval_fuzz;
  if (p != nullptr && p == window) {
    window_in_use = false;
    return;
  }
  std::free(p);
}

void operator delete[](void* p, std::size_t) noexcept { operator delete[](p); }
