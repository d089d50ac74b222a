#include "railval/calibration/convert.hpp"

#include <fmt/format.h>

#include <memory>
#include <stdexcept>

#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/input_files.hpp"
#include "railval/acquisition/progress.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/calibration/strain_converter.hpp"

namespace railval::calibration {

std::string ConvertSummary::brief() const {
  std::string s = fmt::format(
      "converted {} rows (t {} .. {} s): {} force channels, {} channels "
      "passed through",
      rows, t_begin_s, t_end_s, force_channels.size(), passed_through.size());
  if (zeroed_from_record) {
    s += "; offsets re-zeroed from the record:";
    for (const auto& o : offsets) {
      s += fmt::format("\n  {} {:.6g}, {} {:.6g} {} ({} samples)", o.channel_P, o.eps_P0,
                       o.channel_Q, o.eps_Q0, strain_unit, o.samples);
    }
  } else {
    s += "; offsets from the calibration";
  }
  return s + "\n";
}

// The file loop around StrainConverter (strain_converter.hpp), which holds
// the channel checks and the arithmetic.
ConvertSummary convert_record(const std::filesystem::path& in, const Calibration& cal,
                              const ConvertOptions& options, const std::filesystem::path& out) {
  namespace acq = railval::acquisition;
  if (options.block_rows == 0)
    throw std::invalid_argument("convert_record: block_rows must be > 0");
  const std::string file = in.string();
  acq::refuse_overwriting_inputs(out, {in});
  if (options.zero_from_s)
    check_zero_interval(options.zero_from_s->first, options.zero_from_s->second);
  acq::ReadOptions read_options;
  read_options.strain_unit = options.strain_unit;
  read_options.block_rows = options.block_rows;
  std::unique_ptr<acq::RecordReader> reader = acq::open_record(in, read_options);

  StrainConverterOptions converter_options;
  converter_options.keep_strain = options.keep_strain;
  converter_options.source = file;
  converter_options.header_row = reader->header_row();  // for messages about channels
  StrainConverter converter(reader->header(), cal, converter_options);

  ConvertSummary summary;
  summary.strain_unit = reader->header().strain_unit;
  summary.passed_through = converter.passed_through();
  summary.force_channels = converter.force_channels();

  acq::Block block;  // allocated by the first read, reused after
  const bool show = options.progress && acq::Progress::stderr_is_terminal();

  // --- Pass 1 (optional): mean strain of each bridge over the unloaded stretch.
  if (options.zero_from_s) {
    ZeroOffsetAccumulator zero(converter, options.zero_from_s->first, options.zero_from_s->second);
    acq::Progress progress("zeroing", show);
    auto zero_reader = acq::open_record(in, read_options);
    bool more = true;
    while (more && zero_reader->read(block) > 0) {
      more = zero.add(block);
      if (show) {
        progress.update(zero_reader->progress(),
                        fmt::format("{:.1f} s of record", block.column(0).back()));
      }
    }
    progress.finish();
    converter.set_offsets(zero.offsets());
    summary.zeroed_from_record = true;
  }
  summary.offsets = converter.offsets();

  // --- Pass 2: convert block by block into one reused output block.
  auto writer = acq::create_record(out, converter.output_header());
  acq::Block out_block(converter.output_header().channels.size(), options.block_rows);
  acq::Progress progress("converting", show);
  bool first = true;
  while (reader->read(block) > 0) {
    const auto t = block.column(0);
    if (first) summary.t_begin_s = t.front();
    first = false;
    summary.t_end_s = t.back();
    converter.convert(block, out_block);
    writer->write(out_block);
    summary.rows += block.rows();
    if (show) {  // formatting allocates: only when drawn
      progress.update(reader->progress(), fmt::format("{:.1f} s of record", summary.t_end_s));
    }
  }
  progress.finish();
  // A header without rows is a valid empty record, but no conversion: an
  // empty force file would pass for a result (the writer removes its
  // temporary file).
  if (summary.rows == 0) {
    throw_input_error({file, 0, acq::kTimeChannel},
                      "expected at least one row of samples to convert, got a header and no rows");
  }
  writer->commit();
  return summary;
}

}  // namespace railval::calibration
