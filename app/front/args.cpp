#include "app/front/args.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "app/config/validate.hpp"
#include "app/front/report.hpp"

namespace forcelab::app::cli {

namespace {

/// "forcelab sweep --merge --help": where the command's flags are listed.
std::string helpCall(const Command& c) {
  std::string s = "forcelab";
  for (std::string_view part : {c.name, c.mode}) {
    if (part.empty()) continue;
    s += ' ';
    s += part;
  }
  return s + " --help";
}

const Flag* findFlag(const Command& c, std::string_view name) {
  for (const Flag& f : c.flags)
    if (f.name == name) return &f;
  return nullptr;
}

/// "--out, --jobs, --shard or --help": every flag of the command, for "allowed ...".
std::string flagList(const Command& c) {
  std::string s;
  const std::size_t n = c.flags.size() + 1;  // and --help
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) s += i + 1 == n ? " or " : ", ";
    s += i < c.flags.size() ? std::string(c.flags[i].name) : std::string("--help");
  }
  return s;
}

std::string quoted(std::string_view v) {
  std::string q(1, '\'');
  q += cfg::shorten(std::string(v));
  q += '\'';
  return q;
}

/// "--FLAG VALUE" or "--FLAG" as the usage writes it.
std::string flagForm(const Flag& f) {
  std::string s(f.name);
  if (!f.value.empty()) {
    s += ' ';
    s += f.value;
  }
  return s;
}

/// The first line of the synopsis: the command's form in messages.
std::string_view form(const Command& c) { return c.synopsis.substr(0, c.synopsis.find('\n')); }

std::string unknownFlag(const Command& c, std::string_view given) {
  std::vector<std::string_view> names;
  for (const Flag& f : c.flags) names.push_back(f.name);
  names.push_back("--help");
  const std::string_view near = nearest(given, names);
  std::string msg(given);
  msg += ": found an unknown flag";
  if (!c.name.empty()) {
    msg += " for forcelab ";
    msg += c.name;
  }
  if (!c.mode.empty()) {
    msg += ' ';
    msg += c.mode;
  }
  if (near.empty()) return msg + "; allowed " + flagList(c);
  const Flag* f = findFlag(c, near);
  return msg + "; allowed " + (f ? flagForm(*f) : std::string(near)) +
         " (the nearest; every flag in " + helpCall(c) + ")";
}

}  // namespace

bool Args::has(std::string_view flag) const {
  return std::any_of(given_.begin(), given_.end(), [&](const auto& g) { return g.first == flag; });
}

std::string Args::value(std::string_view flag) const {
  for (const auto& g : given_)
    if (g.first == flag) return g.second;
  return {};
}

std::vector<std::string> Args::values(std::string_view flag) const {
  std::vector<std::string> out;
  for (const auto& g : given_)
    if (g.first == flag) out.push_back(g.second);
  return out;
}

std::string Args::who() const {
  std::string w = "forcelab";
  if (!command_->name.empty()) {
    w += ' ';
    w += command_->name;
  }
  return w;
}

std::string_view nearest(std::string_view given, std::span<const std::string_view> names) {
  // Levenshtein distance with a row of at most the longest name (names are short flags; a long
  // `given` is cut: a 10,000-character argument costs no more than a 64-character one).
  const std::string_view g = given.substr(0, 64);
  std::string_view best;
  std::size_t best_d = 3;
  std::vector<std::size_t> prev, cur;
  for (std::string_view n : names) {
    if (g.size() >= 3 && n.substr(0, g.size()) == g) return n;  // "--scen" -> "--scenario"
    prev.resize(n.size() + 1);
    cur.resize(n.size() + 1);
    for (std::size_t j = 0; j <= n.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= g.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= n.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (g[i - 1] != n[j - 1])});
      std::swap(prev, cur);
    }
    if (prev[n.size()] < best_d) {
      best_d = prev[n.size()];
      best = n;
    }
  }
  return best;
}

std::optional<Args> parse(const Command& c, std::span<char* const> argv, std::string& err) {
  Args a;
  a.command_ = &c;
  bool options_end = false;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string_view arg = argv[i];
    if (options_end || arg.size() < 2 || arg.substr(0, 2) != "--") {
      a.positional_.emplace_back(arg);
      continue;
    }
    if (arg == "--") {
      options_end = true;
      continue;
    }
    const std::size_t eq = arg.find('=');
    const std::string_view name = arg.substr(0, eq);
    if (!c.mode.empty() && arg == c.mode) continue;  // the switch that chose this command
    const Flag* f = findFlag(c, name);
    if (f == nullptr) {
      err = unknownFlag(c, arg.substr(0, std::min<std::size_t>(eq, 200)));
      return std::nullopt;
    }
    std::string value;
    if (f->value.empty()) {
      if (eq != std::string_view::npos) {
        err = std::string(name) + ": found the value " + quoted(arg.substr(eq + 1)) +
              " for a flag that takes none; allowed " + std::string(name) + " alone";
        return std::nullopt;
      }
    } else if (eq != std::string_view::npos) {
      value = arg.substr(eq + 1);
    } else if (i + 1 >= argv.size()) {
      err = std::string(name) + ": found no " + std::string(f->value) + " after it; allowed " +
            flagForm(*f) + " or " + std::string(name) + "=" + std::string(f->value);
      return std::nullopt;
    } else if (std::strncmp(argv[i + 1], "--", 2) == 0) {
      err = std::string(name) + ": found the flag " + quoted(argv[i + 1]) + " where its " +
            std::string(f->value) + " should be; allowed " + flagForm(*f) + " (or " +
            std::string(name) + "=" + std::string(f->value) + " for a value that starts with --)";
      return std::nullopt;
    } else {
      value = argv[++i];
    }
    if (!f->repeatable && a.has(f->name)) {
      err = std::string(name) + ": found it a second time; allowed it once";
      return std::nullopt;
    }
    if (f->check != nullptr) {
      const std::string problem = f->check(value);
      if (!problem.empty()) {
        err = std::string(name) + ": " + problem;
        return std::nullopt;
      }
    }
    a.given_.emplace_back(f->name, std::move(value));
  }
  const int n = static_cast<int>(a.positional_.size());
  if (n < c.min_positional) {
    err = "found no " + std::string(c.positional) + "; allowed " + std::string(form(c));
    return std::nullopt;
  }
  if (c.max_positional >= 0 && n > c.max_positional) {
    const std::string& extra = a.positional_[static_cast<std::size_t>(c.max_positional)];
    if (c.positional.empty()) {
      err = quoted(extra) + ": found an argument that is not a flag; allowed the flags " +
            flagList(c);
      if (extra.size() > 5 && extra.substr(extra.size() - 5) == ".yaml")
        err += " (a scenario is given with --scenario " + cfg::shorten(extra) + ")";
    } else {
      err = quoted(extra) + ": found a second " + std::string(c.positional) + "; allowed " +
            std::string(form(c));
    }
    return std::nullopt;
  }
  return a;
}

std::string usage(const Command& c) {
  std::string s = "usage: " + std::string(c.synopsis) + "\n\n";
  constexpr std::size_t kColumn = 22;
  for (const Flag& f : c.flags) {
    std::string head = "  " + flagForm(f);
    head += head.size() + 1 < kColumn ? std::string(kColumn - head.size(), ' ') : "  ";
    std::string_view help = f.help;
    bool first = true;
    while (true) {
      const std::size_t nl = help.find('\n');
      s += (first ? head : std::string(kColumn, ' ')) + std::string(help.substr(0, nl)) + "\n";
      first = false;
      if (nl == std::string_view::npos) break;
      help = help.substr(nl + 1);
    }
  }
  s += "  --help, -h          this text\n";
  if (!c.epilog.empty()) {
    s += '\n';
    s += c.epilog;
  }
  return s;
}

int dispatch(std::span<const Command* const> commands, int argc, char** argv) {
  const std::span<char* const> all(argv + 1, static_cast<std::size_t>(std::max(argc - 1, 0)));
  const Command* chosen = nullptr;
  std::span<char* const> rest = all;
  for (const Command* c : commands) {
    if (c->name.empty()) continue;
    if (all.empty() || all[0] != c->name) continue;
    const auto args = all.subspan(1);
    if (!c->mode.empty() &&
        std::none_of(args.begin(), args.end(), [&](const char* a) { return a == c->mode; }))
      continue;
    chosen = c;
    rest = args;
    break;
  }
  if (chosen == nullptr) {
    for (const Command* c : commands)
      if (c->name.empty()) chosen = c;
  }
  if (chosen == nullptr) return 1;
  for (const char* a : rest) {
    if (std::strcmp(a, "--") == 0) break;
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      const std::string u = usage(*chosen);
      if (!sayOut(u)) {
        sayError("cannot write to standard output");
        return 1;
      }
      return 0;
    }
  }
  std::string err;
  const std::optional<Args> parsed = parse(*chosen, rest, err);
  if (!parsed) {
    std::string who = "forcelab";
    if (!chosen->name.empty()) {
      who += ' ';
      who += chosen->name;
    }
    sayAs(who, err + " (see " + helpCall(*chosen) + ")");
    return 2;
  }
  return chosen->run(*parsed);
}

void say(const Args& a, const std::string& msg) { sayAs(a.who(), msg); }

int invalid(const Args& a, const std::string& msg) {
  say(a, msg);
  return 2;
}

int failure(const Args& a, const std::string& msg) {
  say(a, msg);
  return 1;
}

std::string refused(std::string_view v, std::string_view allowed) {
  return "found " + quoted(v) + "; allowed " + std::string(allowed);
}

std::string fileName(std::string_view v) {
  return v.empty() ? "found an empty file name; allowed a path to a file" : "";
}

std::string folderName(std::string_view v) {
  return v.empty() ? "found an empty folder name; allowed a folder for the outputs" : "";
}

std::string jobCount(std::string_view v) {
  long long n = 0;
  return cfg::parseInt(std::string(v), n) && n >= 1 && n <= 4096
             ? ""
             : refused(v, "a number of worker threads in 1..4096");
}

std::string pngFile(std::string_view v) {
  const auto dot = v.rfind('.');
  const std::string_view ext = dot == std::string_view::npos ? "" : v.substr(dot);
  return ext == ".png" || ext == ".PNG" ? "" : refused(v, "a file name ending in .png");
}

}  // namespace forcelab::app::cli
