#include "app/front/desktop_prefs.hpp"

#ifdef FORCELAB_HAVE_UI

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "app/config/validate.hpp"
#include "app/output/atomic_file.hpp"

namespace forcelab::app {

namespace {

/// The largest prefs file read (a few lines are written).
constexpr std::size_t kMaxPrefsBytes = 4096;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

/// One "key = value" line into `p`; false with what is wrong.
bool applyLine(const std::string& key, const std::string& value, ui::LayoutPrefs& p,
               std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  const bool number = !value.empty() && end != nullptr && *end == '\0' && std::isfinite(v);
  if (key == "left_width") {
    if (!number || v < 0 || v > 10000) {
      what = "left_width: found '" + value + "'; allowed 0 (the default) or pixels up to 10000";
      return false;
    }
    p.left_width = static_cast<float>(v);
    return true;
  }
  if (key == "plot_fraction") {
    if (!number || v < ui::LayoutPrefs::kMinPlotFraction || v > ui::LayoutPrefs::kMaxPlotFraction) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "plot_fraction: found '%s'; allowed %.2f to %.2f",
                    value.c_str(), static_cast<double>(ui::LayoutPrefs::kMinPlotFraction),
                    static_cast<double>(ui::LayoutPrefs::kMaxPlotFraction));
      what = buf;
      return false;
    }
    p.plot_fraction = static_cast<float>(v);
    return true;
  }
  what = "found key '" + key + "'; allowed left_width, plot_fraction";
  return false;
}

}  // namespace

std::string desktopPrefsPath() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg != nullptr && *xdg == '/') return std::string(xdg) + "/forcelab/desktop.ini";
  const char* home = std::getenv("HOME");
  if (home != nullptr && *home == '/') return std::string(home) + "/.config/forcelab/desktop.ini";
  return {};
}

ui::LayoutPrefs loadLayoutPrefs(const std::string& path, std::string& warning) {
  ui::LayoutPrefs p;
  std::error_code ec;
  if (path.empty() || !std::filesystem::exists(path, ec)) return p;
  ConfigError ce;
  const std::optional<std::string> text = readConfigFile(path, kMaxPrefsBytes, "layout file", ce);
  if (!text) {
    warning = ce.str() + " (the default layout is used)";
    return p;
  }
  std::istringstream in(*text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    const auto eq = line.find('=');
    std::string what;
    ui::LayoutPrefs next = p;
    if (eq == std::string::npos) {
      what = "found '" + line + "'; allowed KEY = VALUE";
    } else if (applyLine(trim(line.substr(0, eq)), trim(line.substr(eq + 1)), next, what)) {
      p = next;
      continue;
    }
    if (warning.empty()) warning = path + ":" + std::to_string(n) + ": " + what + " (ignored)";
  }
  return p;
}

bool saveLayoutPrefs(const std::string& path, const ui::LayoutPrefs& p, std::string& err) {
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  if (ec) {
    err = path + ": cannot create its folder: " + ec.message();
    return false;
  }
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "# forcelab's desktop layout, written when the app closes\n"
                "left_width = %.0f\nplot_fraction = %.3f\n",
                static_cast<double>(p.left_width), static_cast<double>(p.plot_fraction));
  return writeFileAtomic(path, buf, err);
}

}  // namespace forcelab::app

#endif
