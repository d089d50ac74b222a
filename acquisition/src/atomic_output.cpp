#include "railval/acquisition/atomic_output.hpp"

#include <unistd.h>

#include <stdexcept>
#include <system_error>

namespace railval::acquisition {

AtomicOutput::AtomicOutput(std::filesystem::path target) : target_(std::move(target)) {
  // Same directory as the target so the final rename stays on one filesystem.
  temporary_ = target_;
  temporary_ += ".tmp" + std::to_string(::getpid());
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

void AtomicOutput::commit() {
  std::error_code error;
  std::filesystem::rename(temporary_, target_, error);
  if (error) {
    throw std::runtime_error("cannot move " + temporary_.string() + " to " + target_.string() +
                             ": " + error.message());
  }
  committed_ = true;
}

}  // namespace railval::acquisition
