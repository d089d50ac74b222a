#include "railval/acquisition/toml_reader.hpp"

#include "railval/acquisition/input_files.hpp"

namespace railval::acquisition {

toml::table parse_toml_file(const std::filesystem::path& file, std::string_view what) {
  const std::string name = file.string();
  const std::string text = read_input_text(file, what);
  try {
    return toml::parse(text, std::string_view(name));
  } catch (const toml::parse_error& e) {
    throw_input_error({name, static_cast<std::int64_t>(e.source().begin.line), {}},
                      fmt::format("expected TOML, got a syntax error: {}", e.description()));
  }
}

}  // namespace railval::acquisition
