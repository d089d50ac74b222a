#include "railval/output_guard.hpp"

#include <fmt/format.h>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/input_files.hpp"

namespace railval::app {

namespace fs = std::filesystem;

void check_outputs(std::span<const OutputPath> outputs, std::initializer_list<fs::path> inputs) {
  for (auto o = outputs.begin(); o != outputs.end(); ++o) {
    if (o->path.empty()) continue;
    acquisition::check_output_path(o->path, o->option);
    acquisition::refuse_overwriting_inputs(o->path, inputs, o->option);
    for (auto other = outputs.begin(); other != o; ++other) {
      if (!other->path.empty() && acquisition::same_file(o->path, other->path)) {
        throw_input_error({fmt::format("{} {}", o->option, o->path.string())},
                          fmt::format("expected a path other than the output of {} '{}'",
                                      other->option, other->path.string()));
      }
    }
  }
}

void refuse_outputs_over_read_inputs(std::span<const OutputPath> outputs) {
  for (const OutputPath& o : outputs) {
    if (!o.path.empty()) acquisition::refuse_overwriting_inputs(o.path, {}, o.option);
  }
}

}  // namespace railval::app
