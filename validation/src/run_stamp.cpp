#include "railval/validation/run_stamp.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cstdio>
#include <sstream>

#include "railval/acquisition/atomic_output.hpp"

namespace railval::validation {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;
constexpr std::uint64_t kFnvPrime = 1099511628211ull;

std::uint64_t fnv1a(std::uint64_t h, std::string_view bytes) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= kFnvPrime;
  }
  return h;
}

toml::array files_array(const std::vector<StampedFile>& files) {
  toml::array out;
  for (const StampedFile& f : files) {
    toml::table t;
    t.insert("path", f.path);
    t.insert("digest", f.digest);
    t.insert("bytes", static_cast<std::int64_t>(f.bytes));
    out.push_back(std::move(t));
  }
  return out;
}

bool read_files(const toml::table& doc, std::string_view key, std::vector<StampedFile>& out) {
  const toml::array* array = doc[key].as_array();
  if (array == nullptr) return false;
  for (const toml::node& n : *array) {
    const toml::table* t = n.as_table();
    if (t == nullptr) return false;
    const auto path = (*t)["path"].value<std::string>();
    const auto digest = (*t)["digest"].value<std::string>();
    const auto bytes = (*t)["bytes"].value<std::int64_t>();
    if (!path || !digest || !bytes || *bytes < 0) return false;
    out.push_back({*path, *digest, static_cast<std::uintmax_t>(*bytes)});
  }
  return true;
}

}  // namespace

std::string text_digest(std::string_view text) {
  return fmt::format("{:016x}", fnv1a(kFnvOffset, text));
}

std::optional<std::string> file_digest(const fs::path& file) {
  std::FILE* in = std::fopen(file.c_str(), "rb");
  if (in == nullptr) return std::nullopt;
  std::uint64_t h = kFnvOffset;
  char buffer[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, in)) > 0) h = fnv1a(h, {buffer, n});
  const bool failed = std::ferror(in) != 0;
  std::fclose(in);
  if (failed) return std::nullopt;
  return fmt::format("{:016x}", h);
}

RunStamp make_run_stamp(std::string id, std::string definition_digest,
                        const std::vector<fs::path>& inputs, const fs::path& run_dir,
                        const std::vector<std::string>& outputs) {
  RunStamp s{std::move(id), std::move(definition_digest), {}, {}, 0.0, {}};
  for (const fs::path& input : inputs) {
    const fs::path absolute = fs::absolute(input).lexically_normal();
    bool seen = false;
    for (const StampedFile& f : s.inputs) seen = seen || f.path == absolute.string();
    if (seen) continue;
    s.inputs.push_back({absolute.string(), file_digest(absolute).value_or("unreadable"),
                        fs::file_size(absolute)});
  }
  for (const std::string& output : outputs)
    s.outputs.push_back({output, file_digest(run_dir / output).value_or("unreadable"),
                         fs::file_size(run_dir / output)});
  return s;
}

void write_run_stamp(const fs::path& file, const RunStamp& s) {
  toml::table doc;
  doc.insert("railval_run_stamp", 1);
  doc.insert("id", s.id);
  doc.insert("definition_digest", s.definition_digest);
  doc.insert("wall_s", s.wall_s);
  doc.insert("summary", s.summary);
  doc.insert("inputs", files_array(s.inputs));
  doc.insert("outputs", files_array(s.outputs));
  std::ostringstream text;
  text << "# A finished campaign run: what defined it, what it read, what it wrote.\n"
       << "# railval campaign run keeps the run while all of it still holds.\n"
       << toml::toml_formatter(doc) << "\n";
  acquisition::write_file_atomically(file, text.str());
}

std::optional<RunStamp> read_run_stamp(const fs::path& file, std::string& why) {
  if (!fs::exists(file)) {
    why = "not run yet";
    return std::nullopt;
  }
  toml::table doc;
  try {
    doc = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    why = fmt::format("its stamp {} does not parse ({})", file.string(), e.description());
    return std::nullopt;
  }
  RunStamp s;
  const auto version = doc["railval_run_stamp"].value<std::int64_t>();
  const auto id = doc["id"].value<std::string>();
  const auto digest = doc["definition_digest"].value<std::string>();
  if (!version || *version != 1 || !id || !digest || !read_files(doc, "inputs", s.inputs) ||
      !read_files(doc, "outputs", s.outputs)) {
    why = fmt::format("its stamp {} is incomplete", file.string());
    return std::nullopt;
  }
  s.id = *id;
  s.definition_digest = *digest;
  s.wall_s = doc["wall_s"].value_or(0.0);
  s.summary = doc["summary"].value_or(std::string());
  return s;
}

std::string stamp_mismatch(const RunStamp& s, std::string_view definition_digest,
                           const fs::path& run_dir) {
  if (s.definition_digest != definition_digest) return "its definition in the campaign changed";
  for (const StampedFile& f : s.inputs) {
    std::error_code ec;
    if (fs::file_size(f.path, ec) != f.bytes || ec || file_digest(f.path) != f.digest)
      return fmt::format("input {} changed", f.path);
  }
  for (const StampedFile& f : s.outputs) {
    std::error_code ec;
    const fs::path path = run_dir / f.path;
    if (fs::file_size(path, ec) != f.bytes || ec || file_digest(path) != f.digest)
      return fmt::format("output {} is missing or altered", path.string());
  }
  return {};
}

}  // namespace railval::validation
