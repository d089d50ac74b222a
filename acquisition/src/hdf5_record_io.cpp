// HDF5 records (docs/formats.md): one 1-D float64 dataset per channel
// at the root, named by the channel, chunked and extendible, with a string
// attribute "unit"; record metadata as root attributes. HDF5 1.10 C API.

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/input_files.hpp"
#include "railval/acquisition/number_format.hpp"
#include "record_io_internal.hpp"

namespace railval::acquisition::detail {
namespace {

constexpr const char* kVersionAttr = "railval_record";
constexpr long long kVersion = 1;
constexpr const char* kOrderAttr = "channel_order";
constexpr const char* kDirectionAttr = "running_direction";
constexpr const char* kStrainUnitAttr = "strain_unit";
constexpr const char* kUnitAttr = "unit";
// 16384 samples = 128 KiB per chunk: large enough for fast sequential I/O,
// small enough that HDF5's default 1 MiB per-dataset chunk cache holds it.
constexpr hsize_t kChunkRows = 16384;

// Owns one hid_t and closes it with the matching H5?close.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer close) : id_(id), close_(close) {}
  Hid(Hid&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Hid& operator=(Hid&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = other.id_;
      close_ = other.close_;
      other.id_ = -1;
    }
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now; returns false when HDF5 reports a failure (e.g. a failed flush).
  bool reset() {
    bool ok = true;
    if (id_ >= 0 && close_ != nullptr) ok = close_(id_) >= 0;
    id_ = -1;
    return ok;
  }

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

// HDF5 prints its error stack to stderr by default; railval reports errors
// itself. Called before every open/create (the default stack is per thread
// in thread-safe builds).
void quiet_hdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// The innermost description on HDF5's error stack (the root cause, e.g.
// "truncated file: eof = ..."), then clears the stack.
std::string hdf5_error_detail() {
  std::string detail;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* error, void* data) -> herr_t {
        if (error->desc != nullptr && error->desc[0] != '\0') {
          *static_cast<std::string*>(data) = error->desc;
        }
        return 0;
      },
      &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail.empty() ? std::string("HDF5 gave no detail") : detail;
}

Hid string_type(H5T_cset_t cset) {
  Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), cset);
  return type;
}

// ---- reading ----

class Hdf5RecordReader final : public RecordReader {
 public:
  Hdf5RecordReader(const std::filesystem::path& path, const ReadOptions& options)
      : path_(path), name_(path.string()), options_(options) {
    validate_read_options(options_);
    quiet_hdf5();
    open_file();
    read_root_attributes();
    open_channels();
    check_strain_unit();
  }

  const RecordHeader& header() const override { return header_; }
  const std::filesystem::path& path() const override { return path_; }
  std::uint64_t rows_read() const override { return rows_read_; }
  std::optional<std::uint64_t> total_rows() const override { return total_; }
  double progress() const override {
    return total_ == 0 ? 1.0 : static_cast<double>(rows_read_) / static_cast<double>(total_);
  }

  std::size_t read(Block& block) override {
    const std::size_t n = header_.channels.size();
    block.reset(n, options_.block_rows);
    const std::uint64_t left = total_ - rows_read_;
    const auto rows = static_cast<std::size_t>(std::min<std::uint64_t>(left, options_.block_rows));
    block.set_rows(rows);
    if (rows == 0) return 0;
    if (!memory_space_.valid() || memory_rows_ != rows) {
      const hsize_t dims[1] = {rows};
      memory_space_ = Hid(H5Screate_simple(1, dims, nullptr), H5Sclose);
      memory_rows_ = rows;
    }
    const hsize_t start[1] = {rows_read_};
    const hsize_t count[1] = {rows};
    for (std::size_t c = 0; c < n; ++c) {
      const hid_t space = file_spaces_[c].get();
      if (H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
          H5Dread(datasets_[c].get(), H5T_NATIVE_DOUBLE, memory_space_.get(), space, H5P_DEFAULT,
                  block.column_storage(c)) < 0) {
        const std::string detail = hdf5_error_detail();
        throw_input_error(
            {name_, static_cast<std::int64_t>(rows_read_ + 1), header_.channels[c].name},
            fmt::format("expected readable samples {}..{}, got an HDF5 read error "
                        "(corrupt file?): {}",
                        rows_read_ + 1, rows_read_ + rows, detail));
      }
      check_values(block, c, rows);
    }
    rows_read_ += rows;
    return rows;
  }

 private:
  [[noreturn]] void fail(std::string_view what, std::string_view channel = {}) const {
    throw_input_error({name_, 0, channel}, what);
  }

  void open_file() {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path_, error)) {
      fail(std::filesystem::exists(path_, error) ? "expected a regular file, got something else"
                                                 : "cannot open for reading: no such file");
    }
    const htri_t is_hdf5 = H5Fis_hdf5(name_.c_str());
    if (is_hdf5 == 0) {
      fail(
          "expected an HDF5 file, got a file without the HDF5 signature (not HDF5, or cut "
          "before its superblock)");
    }
    if (is_hdf5 > 0) file_ = Hid(H5Fopen(name_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file_.valid()) {
      fail(
          fmt::format("expected a readable HDF5 file, got one HDF5 cannot open (truncated or "
                      "corrupt?): {}",
                      hdf5_error_detail()));
    }
    note_input_file(path_);
    root_ = Hid(H5Gopen2(file_.get(), "/", H5P_DEFAULT), H5Gclose);
    if (!root_.valid()) {
      fail(fmt::format("cannot open the root group: {}", hdf5_error_detail()));
    }
  }

  bool has_attribute(hid_t object, const char* attribute) const {
    const htri_t exists = H5Aexists(object, attribute);
    if (exists < 0)
      fail(fmt::format("cannot look up attribute '{}': {}", attribute, hdf5_error_detail()));
    return exists > 0;
  }

  // One scalar attribute, opened and checked for its type class.
  Hid open_attribute(hid_t object, const char* attribute, H5T_class_t expected_class,
                     std::string_view channel, Hid& type) const {
    Hid attr(H5Aopen(object, attribute, H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) {
      fail(fmt::format("cannot open attribute '{}': {}", attribute, hdf5_error_detail()), channel);
    }
    type = Hid(H5Aget_type(attr.get()), H5Tclose);
    Hid space(H5Aget_space(attr.get()), H5Sclose);
    const bool is_class = type.valid() && H5Tget_class(type.get()) == expected_class;
    if (!is_class || !space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1) {
      fail(fmt::format("expected attribute '{}' to be a single {}, got another type or shape",
                       attribute, expected_class == H5T_STRING ? "string" : "integer"),
           channel);
    }
    return attr;
  }

  long long read_int_attribute(hid_t object, const char* attribute) const {
    Hid type;
    Hid attr = open_attribute(object, attribute, H5T_INTEGER, {}, type);
    long long value = 0;
    if (H5Aread(attr.get(), H5T_NATIVE_LLONG, &value) < 0) {
      fail(fmt::format("cannot read attribute '{}': {}", attribute, hdf5_error_detail()));
    }
    return value;
  }

  std::string read_string_attribute(hid_t object, const char* attribute,
                                    std::string_view channel = {}) const {
    Hid type;
    Hid attr = open_attribute(object, attribute, H5T_STRING, channel, type);
    if (H5Tis_variable_str(type.get()) > 0) {
      Hid memory_type = string_type(H5Tget_cset(type.get()));
      char* text = nullptr;
      if (H5Aread(attr.get(), memory_type.get(), &text) < 0) {
        fail(fmt::format("cannot read attribute '{}': {}", attribute, hdf5_error_detail()),
             channel);
      }
      std::string value = text != nullptr ? text : "";
      H5free_memory(text);
      return value;
    }
    // Fixed-length string (e.g. written by HDFView or numpy 'S' arrays): read
    // the raw bytes with the file's own type, then cut the padding.
    const std::size_t size = H5Tget_size(type.get());
    std::string bytes(size, '\0');
    if (H5Aread(attr.get(), type.get(), bytes.data()) < 0) {
      fail(fmt::format("cannot read attribute '{}': {}", attribute, hdf5_error_detail()), channel);
    }
    bytes.resize(std::min(bytes.size(), bytes.find('\0')));
    if (H5Tget_strpad(type.get()) == H5T_STR_SPACEPAD) {
      while (!bytes.empty() && bytes.back() == ' ') bytes.pop_back();
    }
    return bytes;
  }

  void read_root_attributes() {
    const hid_t root = root_.get();
    if (!has_attribute(root, kVersionAttr)) {
      fail(
          fmt::format("expected a railval record (root attribute '{}'), got an HDF5 file "
                      "without it (foreign HDF5 file?)",
                      kVersionAttr));
    }
    const long long version = read_int_attribute(root, kVersionAttr);
    if (version != kVersion) {
      fail(fmt::format("expected {} = {}, got {}", kVersionAttr, kVersion, version));
    }
    if (!has_attribute(root, kDirectionAttr)) {
      fail(fmt::format("expected root attribute '{}', got none", kDirectionAttr));
    }
    const long long direction = read_int_attribute(root, kDirectionAttr);
    if (direction != 1 && direction != -1) {
      fail(fmt::format("expected {} +1 or -1, got {}", kDirectionAttr, direction));
    }
    header_.running_direction = static_cast<int>(direction);
    if (has_attribute(root, kStrainUnitAttr)) {
      declared_strain_unit_ = read_string_attribute(root, kStrainUnitAttr);
    }
    if (!has_attribute(root, kOrderAttr)) {
      fail(fmt::format("expected root attribute '{}', got none", kOrderAttr));
    }
    channel_order_ = read_string_attribute(root, kOrderAttr);

    // Free attributes: every other string attribute of the root. The C
    // callback only collects names (no exceptions through HDF5).
    std::vector<std::string> names;
    hsize_t index = 0;
    const herr_t status = H5Aiterate2(
        root, H5_INDEX_NAME, H5_ITER_INC, &index,
        [](hid_t, const char* attribute, const H5A_info_t*, void* data) -> herr_t {
          static_cast<std::vector<std::string>*>(data)->emplace_back(attribute);
          return 0;
        },
        &names);
    if (status < 0) fail(fmt::format("cannot list root attributes: {}", hdf5_error_detail()));
    for (const auto& attribute : names) {
      if (is_reserved_attribute(attribute)) continue;
      Hid attr(H5Aopen(root, attribute.c_str(), H5P_DEFAULT), H5Aclose);
      Hid type(attr.valid() ? H5Aget_type(attr.get()) : -1, H5Tclose);
      // Non-string attributes (added by other tools) are not railval metadata; skip them.
      if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING) continue;
      header_.attributes[attribute] = read_string_attribute(root, attribute.c_str());
    }
  }

  void open_channels() {
    std::string_view order = channel_order_;
    while (true) {
      const auto newline = order.find('\n');
      const std::string channel(order.substr(0, newline));
      open_channel(channel);
      if (newline == std::string_view::npos) break;
      order.remove_prefix(newline + 1);
    }
    if (header_.channels.front().name != kTimeChannel) {
      fail(fmt::format("expected {} as the first entry of '{}', got '{}'", kTimeChannel, kOrderAttr,
                       header_.channels.front().name),
           kTimeChannel);
    }
  }

  void open_channel(const std::string& channel) {
    if (channel.empty() || channel == "." || channel.find('/') != std::string::npos) {
      fail(fmt::format("expected channel names in '{}' (one per line, no '/'), got '{}'",
                       kOrderAttr, channel));
    }
    if (header_.has(channel)) {
      fail(fmt::format("expected each channel once in '{}', got a duplicate", kOrderAttr), channel);
    }
    const htri_t exists = H5Lexists(root_.get(), channel.c_str(), H5P_DEFAULT);
    if (exists <= 0) {
      H5Eclear2(H5E_DEFAULT);
      fail(fmt::format("expected a dataset for this entry of '{}', got none", kOrderAttr), channel);
    }
    Hid dataset(H5Dopen2(root_.get(), channel.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) {
      fail(fmt::format("expected a dataset, got another kind of object: {}", hdf5_error_detail()),
           channel);
    }
    Hid type(H5Dget_type(dataset.get()), H5Tclose);
    Hid space(H5Dget_space(dataset.get()), H5Sclose);
    if (!type.valid() || H5Tget_class(type.get()) != H5T_FLOAT || H5Tget_size(type.get()) != 8 ||
        !space.valid() || H5Sget_simple_extent_ndims(space.get()) != 1) {
      fail("expected a 1-D float64 dataset, got another type or rank", channel);
    }
    hsize_t length = 0;
    H5Sget_simple_extent_dims(space.get(), &length, nullptr);
    if (header_.channels.empty()) {
      total_ = length;
    } else if (length != total_) {
      fail(fmt::format("expected {} samples (as {}), got {}", total_, header_.channels.front().name,
                       length),
           channel);
    }
    if (!has_attribute(dataset.get(), kUnitAttr)) {
      fail(fmt::format("expected a string attribute '{}' on the dataset, got none", kUnitAttr),
           channel);
    }
    header_.channels.push_back(
        Channel{channel, read_string_attribute(dataset.get(), kUnitAttr, channel)});
    datasets_.push_back(std::move(dataset));
    file_spaces_.push_back(std::move(space));
  }

  void check_strain_unit() {
    std::string unit;
    std::string first;
    for (const auto& channel : header_.channels) {
      if (!is_strain_channel(channel.name)) continue;
      if (!is_strain_unit(channel.unit)) {
        fail(fmt::format("expected strain unit {} or {} in attribute '{}', got '{}'", kMicrostrain,
                         kMillivoltPerVolt, kUnitAttr, channel.unit),
             channel.name);
      }
      if (first.empty()) {
        first = channel.name;
        unit = channel.unit;
      } else if (channel.unit != unit) {
        fail(
            fmt::format("expected the strain unit of '{}' ({}), got {}", first, unit, channel.unit),
            channel.name);
      }
    }
    if (first.empty()) return;  // no strain channels: no strain unit
    if (declared_strain_unit_ && *declared_strain_unit_ != unit) {
      fail(fmt::format("expected root attribute '{}' to match the strain channels' unit {}, got "
                       "'{}'",
                       kStrainUnitAttr, unit, *declared_strain_unit_),
           first);
    }
    if (options_.strain_unit && *options_.strain_unit != unit) {
      fail(fmt::format("expected strain unit '{}' (as requested), the record is in '{}'",
                       *options_.strain_unit, unit),
           first);
    }
    header_.strain_unit = unit;
  }

  void check_values(const Block& block, std::size_t c, std::size_t rows) {
    const double* values = block.column(c).data();
    for (std::size_t r = 0; r < rows; ++r) {
      if (!std::isfinite(values[r])) {
        const std::uint64_t sample = rows_read_ + r + 1;
        throw_input_error({name_, static_cast<std::int64_t>(sample), header_.channels[c].name},
                          fmt::format("expected a finite value at sample {}, got {}", sample,
                                      format_double(values[r])));
      }
    }
    if (c != 0) return;
    for (std::size_t r = 0; r < rows; ++r) {
      if (!(values[r] > last_time_)) {
        const std::uint64_t sample = rows_read_ + r + 1;
        throw_input_error({name_, static_cast<std::int64_t>(sample), kTimeChannel},
                          fmt::format("expected time strictly increasing at sample {} (greater "
                                      "than {}), got {}",
                                      sample, format_double(last_time_), format_double(values[r])));
      }
      last_time_ = values[r];
    }
  }

  std::filesystem::path path_;
  std::string name_;
  ReadOptions options_;
  RecordHeader header_;
  std::string channel_order_;
  std::optional<std::string> declared_strain_unit_;
  Hid file_;
  Hid root_;
  std::vector<Hid> datasets_;
  std::vector<Hid> file_spaces_;  // one per dataset, reselected per block
  Hid memory_space_;
  std::size_t memory_rows_ = 0;
  std::uint64_t total_ = 0;
  std::uint64_t rows_read_ = 0;
  double last_time_ = -std::numeric_limits<double>::infinity();
};

// ---- writing ----

class Hdf5RecordWriter final : public RecordWriter {
 public:
  Hdf5RecordWriter(const std::filesystem::path& path, const RecordHeader& header)
      : header_(checked_write_header(path, header)), output_(path) {
    for (const auto& channel : header_.channels) {
      if (channel.name == "." || channel.name.find('/') != std::string::npos) {
        throw std::invalid_argument(fmt::format(
            "cannot write {}: channel name '{}' cannot be an HDF5 dataset name (no '/', not '.')",
            path.string(), channel.name));
      }
    }
    for (const auto& [key, value] : header_.attributes) {
      if (key.find('\0') != std::string::npos || value.find('\0') != std::string::npos) {
        throw std::invalid_argument(fmt::format(
            "cannot write {}: attribute '{}' holds a NUL character", path.string(), key));
      }
    }
    quiet_hdf5();
    // Object headers in the HDF5 1.8 format: readable by every HDF5 from 1.8
    // (h5py, HDFView, MATLAB), and attributes larger than 64 KiB are allowed.
    Hid access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    H5Pset_libver_bounds(access.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);
    file_ = Hid(H5Fcreate(output_.temporary().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get()),
                H5Fclose);
    if (!file_.valid()) fail("cannot create");
    root_ = Hid(H5Gopen2(file_.get(), "/", H5P_DEFAULT), H5Gclose);
    if (!root_.valid()) fail("cannot open the root group of");

    write_int_attribute(root_.get(), kVersionAttr, kVersion);
    std::string order;
    for (const auto& channel : header_.channels) {
      if (!order.empty()) order += '\n';
      order += channel.name;
    }
    write_string_attribute(root_.get(), kOrderAttr, order);
    write_int_attribute(root_.get(), kDirectionAttr, header_.running_direction > 0 ? 1 : -1);
    if (!header_.strain_unit.empty()) {
      write_string_attribute(root_.get(), kStrainUnitAttr, header_.strain_unit);
    }
    for (const auto& [key, value] : header_.attributes) {
      write_string_attribute(root_.get(), key.c_str(), value);
    }

    Hid create(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    const hsize_t chunk[1] = {kChunkRows};
    H5Pset_chunk(create.get(), 1, chunk);
    H5Pset_fill_time(create.get(), H5D_FILL_TIME_NEVER);  // every sample is written
    Hid link(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_char_encoding(link.get(), H5T_CSET_UTF8);
    const hsize_t dims[1] = {0};
    const hsize_t max_dims[1] = {H5S_UNLIMITED};
    Hid space(H5Screate_simple(1, dims, max_dims), H5Sclose);
    for (const auto& channel : header_.channels) {
      Hid dataset(H5Dcreate2(root_.get(), channel.name.c_str(), H5T_IEEE_F64LE, space.get(),
                             link.get(), create.get(), H5P_DEFAULT),
                  H5Dclose);
      if (!dataset.valid()) fail(fmt::format("cannot create dataset '{}' in", channel.name));
      write_string_attribute(dataset.get(), kUnitAttr, channel.unit);
      datasets_.push_back(std::move(dataset));
    }
    // Raw chunks can be written as they are when memory doubles are the
    // file's IEEE little-endian doubles (every x86-64 and ARM64 machine).
    direct_chunks_ = H5Tequal(H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE) > 0;
    if (direct_chunks_) chunks_.assign(datasets_.size() * kChunkRows, 0.0);
  }

  void write(const Block& block) override {
    if (!file_.valid()) throw std::logic_error("HDF5 record writer: write() after commit()");
    check_write_block(output_.target(), header_, block, rows_written_, last_time_);
    const std::size_t rows = block.rows();
    if (direct_chunks_) {
      // Gather whole chunks in our own reused buffers and hand each finished
      // chunk to HDF5 as it is: no chunk cache, no per-chunk allocation.
      for (std::size_t r = 0; r < rows;) {
        const std::size_t take = std::min<std::size_t>(kChunkRows - buffered_, rows - r);
        for (std::size_t c = 0; c < datasets_.size(); ++c) {
          std::memcpy(chunk_data(c) + buffered_, block.column(c).data() + r, take * sizeof(double));
        }
        buffered_ += take;
        r += take;
        if (buffered_ == kChunkRows) flush_chunks();
      }
    } else {
      write_selection(block, rows);
    }
    rows_written_ += rows;
  }

  void commit() override {
    if (!file_.valid()) throw std::logic_error("HDF5 record writer: commit() twice");
    if (buffered_ > 0) flush_chunks();
    bool ok = true;
    for (auto& dataset : datasets_) ok = dataset.reset() && ok;
    ok = root_.reset() && ok;
    ok = file_.reset() && ok;  // flushes and closes
    if (!ok) fail("cannot close");
    output_.commit();
  }

 private:
  [[noreturn]] void fail(std::string_view what) const {
    throw std::runtime_error(
        fmt::format("{} {}: {}", what, output_.temporary().string(), hdf5_error_detail()));
  }

  double* chunk_data(std::size_t c) { return chunks_.data() + c * kChunkRows; }

  // Writes the buffered rows of every channel as one chunk each (the last
  // chunk of a record may be partial: the rest of it lies beyond the extent).
  void flush_chunks() {
    const hsize_t new_size[1] = {rows_flushed_ + buffered_};
    const hsize_t offset[1] = {rows_flushed_};
    for (std::size_t c = 0; c < datasets_.size(); ++c) {
      const hid_t dataset = datasets_[c].get();
      if (buffered_ < kChunkRows) {
        std::fill(chunk_data(c) + buffered_, chunk_data(c) + kChunkRows, 0.0);
      }
      if (H5Dset_extent(dataset, new_size) < 0 ||
          H5Dwrite_chunk(dataset, H5P_DEFAULT, 0, offset, kChunkRows * sizeof(double),
                         chunk_data(c)) < 0) {
        fail(fmt::format("cannot write dataset '{}' in", header_.channels[c].name));
      }
    }
    rows_flushed_ += buffered_;
    buffered_ = 0;
  }

  // General path (hyperslab selection through HDF5's chunk cache).
  void write_selection(const Block& block, std::size_t rows) {
    if (rows == 0) return;
    const hsize_t new_size[1] = {rows_written_ + rows};
    const hsize_t start[1] = {rows_written_};
    const hsize_t count[1] = {rows};
    Hid memory_space(H5Screate_simple(1, count, nullptr), H5Sclose);
    for (std::size_t c = 0; c < datasets_.size(); ++c) {
      const hid_t dataset = datasets_[c].get();
      if (H5Dset_extent(dataset, new_size) < 0) {
        fail(fmt::format("cannot extend dataset '{}' in", header_.channels[c].name));
      }
      Hid file_space(H5Dget_space(dataset), H5Sclose);
      if (!file_space.valid() ||
          H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) <
              0 ||
          H5Dwrite(dataset, H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT,
                   block.column(c).data()) < 0) {
        fail(fmt::format("cannot write dataset '{}' in", header_.channels[c].name));
      }
    }
  }

  void write_int_attribute(hid_t object, const char* attribute, long long value) const {
    Hid space(H5Screate(H5S_SCALAR), H5Sclose);
    Hid attr(H5Acreate2(object, attribute, H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
             H5Aclose);
    if (!attr.valid() || H5Awrite(attr.get(), H5T_NATIVE_LLONG, &value) < 0) {
      fail(fmt::format("cannot write attribute '{}' in", attribute));
    }
  }

  void write_string_attribute(hid_t object, const char* attribute, const std::string& value) const {
    Hid type = string_type(H5T_CSET_UTF8);
    Hid space(H5Screate(H5S_SCALAR), H5Sclose);
    Hid attr(H5Acreate2(object, attribute, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
             H5Aclose);
    const char* text = value.c_str();
    if (!attr.valid() || H5Awrite(attr.get(), type.get(), &text) < 0) {
      fail(fmt::format("cannot write attribute '{}' in", attribute));
    }
  }

  RecordHeader header_;
  AtomicOutput output_;  // declared first: HDF5 handles close before the temporary is removed
  Hid file_;
  Hid root_;
  std::vector<Hid> datasets_;
  bool direct_chunks_ = false;
  std::vector<double> chunks_;      // one chunk per channel, reused
  std::size_t buffered_ = 0;        // rows waiting in chunks_
  std::uint64_t rows_flushed_ = 0;  // rows handed to HDF5
  std::uint64_t rows_written_ = 0;  // rows accepted by write()
  double last_time_ = -std::numeric_limits<double>::infinity();
};

}  // namespace

std::unique_ptr<RecordReader> open_hdf5_record(const std::filesystem::path& path,
                                               const ReadOptions& options) {
  return std::make_unique<Hdf5RecordReader>(path, options);
}

std::unique_ptr<RecordWriter> create_hdf5_record(const std::filesystem::path& path,
                                                 const RecordHeader& header) {
  return std::make_unique<Hdf5RecordWriter>(path, header);
}

}  // namespace railval::acquisition::detail
