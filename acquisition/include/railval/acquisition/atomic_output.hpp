#pragma once
// An output file written under a temporary name beside the target and renamed
// onto it on commit(); removed if the object dies uncommitted. Every railval
// output goes through this so a failure leaves no partial file.

#include <filesystem>

namespace railval::acquisition {

class AtomicOutput {
 public:
  explicit AtomicOutput(std::filesystem::path target);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  const std::filesystem::path& temporary() const { return temporary_; }
  const std::filesystem::path& target() const { return target_; }
  void commit();  // rename temporary -> target (throws std::runtime_error on failure)

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  bool committed_ = false;
};

}  // namespace railval::acquisition
