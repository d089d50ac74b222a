#pragma once
// Opens an HTML report in Debian's headless chromium, offline, and reads the
// page's status line (#railval-status: charts, rendered, errors, blocked,
// warnings, done); shared by the reports' browser test, the CLI tests
// (campaign and demo reports) and bench/campaign_scaling (render time).
// Header-only: the tests and the bench link nothing for it but nlohmann-json.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace railval::test {

// /usr/bin/chromium (Debian's package), else the first chromium on PATH.
inline std::filesystem::path find_chromium() {
  if (std::filesystem::exists("/usr/bin/chromium")) return "/usr/bin/chromium";
  const char* path = std::getenv("PATH");
  const std::string dirs = path != nullptr ? path : "";
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
    const std::string dir = dirs.substr(begin, end - begin);
    for (const char* name : {"chromium", "chromium-browser"}) {
      const std::filesystem::path candidate = std::filesystem::path(dir) / name;
      if (!dir.empty() && std::filesystem::exists(candidate)) return candidate;
    }
    begin = end + 1;
  }
  return {};
}

inline std::string unescape_html_text(const std::string& text) {
  static const std::vector<std::pair<std::string, std::string>> kEntities = {
      {"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&nbsp;", " "}};
  std::string out;
  for (std::size_t k = 0; k < text.size(); ++k) {
    bool matched = false;
    if (text[k] == '&')
      for (const auto& [entity, c] : kEntities)
        if (text.compare(k, entity.size(), entity) == 0) {
          out += c;
          k += entity.size() - 1;
          matched = true;
          break;
        }
    if (!matched) out += text[k];
  }
  return out;
}

struct BrowserResult {
  nlohmann::json status;  // the page's status line, null when there was none
  std::string problem;    // why there is no status (with chromium's stderr)
  double wall_s = 0;      // chromium's start to its DOM dump [s]
};

// Opens `page` with a fresh profile (next to the page) and all background
// networking off. `virtual_time_budget_ms` > 0 runs the page's timers and
// promises to completion in virtual time however slow the machine (the
// tests); 0 leaves it off, so `wall_s` is the real time until chromium
// dumps the DOM after the page's load (the bench's render time).
inline BrowserResult open_in_chromium(const std::filesystem::path& page,
                                      int virtual_time_budget_ms = 20000) {
  const std::filesystem::path chromium = find_chromium();
  if (chromium.empty())
    return {nullptr,
            "chromium not found (looked for /usr/bin/chromium and chromium on PATH): run "
            "scripts/install-deps.sh, which installs Debian's chromium package (CI does)",
            0};
  const std::filesystem::path dir = std::filesystem::absolute(page).parent_path();
  const std::filesystem::path profile = dir / "chromium-profile", dom = dir / "dom.html",
                              errors = dir / "chromium-stderr.txt";
  std::filesystem::remove_all(profile);
  std::filesystem::create_directories(profile);
  const std::string budget =
      virtual_time_budget_ms > 0 ? " --virtual-time-budget=" + std::to_string(virtual_time_budget_ms)
                                 : std::string();
  // `timeout` ends a chromium that hangs (120 s wall: it takes seconds).
  const std::string command =
      "timeout 120 '" + chromium.string() +
      "' --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync "
      "--disable-default-apps --user-data-dir='" +
      profile.string() + "'" + budget + " --dump-dom 'file://" +
      std::filesystem::absolute(page).string() + "' > '" + dom.string() + "' 2> '" +
      errors.string() + "'";
  const auto start = std::chrono::steady_clock::now();
  const int rc = std::system(command.c_str());
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::filesystem::remove_all(profile);
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string text = slurp(dom);
  const std::string open = "<pre id=\"railval-status\">";
  const std::size_t begin = text.find(open);
  const std::size_t end = begin == std::string::npos ? begin : text.find("</pre>", begin);
  if (begin == std::string::npos || end == std::string::npos)
    return {nullptr,
            "no #railval-status in chromium's DOM dump (exit status " + std::to_string(rc) +
                "); chromium's stderr:\n" + slurp(errors),
            wall_s};
  const std::string line =
      unescape_html_text(text.substr(begin + open.size(), end - begin - open.size()));
  try {
    return {nlohmann::json::parse(line), {}, wall_s};
  } catch (const nlohmann::json::exception& e) {
    return {nullptr, "status is not JSON (" + std::string(e.what()) + "): " + line, wall_s};
  }
}

}  // namespace railval::test
