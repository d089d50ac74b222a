// Short example: build a record of one wheel's forces, stream it to HDF5 in
// blocks, read it back and print what the file holds.
//
//   acquisition_example /tmp/example.h5

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "railval/acquisition/record_io.hpp"

int main(int argc, char** argv) {
  namespace acq = railval::acquisition;
  const char* path = argc > 1 ? argv[1] : "record_example.h5";

  acq::RecordHeader header;
  header.channels = {{"time_s", "s"}, {"W1.L.P_kN", "kN"}, {"W1.L.Q_kN", "kN"}};
  header.attributes["test"] = "acquisition example";

  // 10 s at 500 Hz: a 31.6 kN static wheel load with a 2 Hz bounce and a
  // small lateral force, written 1000 rows at a time through one reused Block.
  constexpr double kRateHz = 500.0;
  constexpr std::size_t kRows = 5000;
  acq::Block block(header.channels.size(), 1000);
  auto writer = acq::create_record(path, header);
  for (std::size_t first = 0; first < kRows; first += block.capacity()) {
    block.set_rows(block.capacity());
    for (std::size_t i = 0; i < block.rows(); ++i) {
      const double t = static_cast<double>(first + i) / kRateHz;
      block.at(i, 0) = t;
      block.at(i, 1) = 31.6 + 3.0 * std::sin(2 * std::numbers::pi * 2.0 * t);
      block.at(i, 2) = 2.0 * std::sin(2 * std::numbers::pi * 0.5 * t);
    }
    writer->write(block);
  }
  writer->commit();  // the file appears only now, complete

  const acq::Record record = acq::read_record(path);
  std::printf("%s: %zu rows\n", path, record.rows());
  for (const auto& channel : record.header.channels) {
    std::printf("  %-10s [%s]\n", channel.name.c_str(), channel.unit.c_str());
  }
  const auto& p = record.column("W1.L.P_kN");
  double p_max = p.front();
  for (double v : p) p_max = std::max(p_max, v);
  std::printf("max P = %.3f kN (expected 34.6)\n", p_max);
  return 0;
}
