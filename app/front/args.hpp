// The one argv parser of forcelab: every subcommand (the desktop app and --headless, compare,
// sweep, sweep --merge) is a Command, a table of its flags, and a function that runs it. The
// parser reads `--flag VALUE` and `--flag=VALUE`, `--` (what follows is positional), and the
// positional arguments; it refuses an unknown flag (naming the nearest one, or every allowed
// one), a missing value, a value for a switch, a flag given twice that is not repeatable, and a
// value its check refuses, each with one line in the form every input error of forcelab has
// ("--FLAG: found X; allowed Y"). --help and -h print the command's usage, made from the same
// table. Adding a subcommand is one Command (its flags and its run function) and one line in the
// dispatch table (cli.cpp).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace forcelab::app::cli {

/// Checks a flag's value: "" when it will do, else "found X; allowed Y" (see refused()).
using Check = std::string (*)(std::string_view value);

/// One flag of a command.
struct Flag {
  std::string_view name;    // "--jobs"
  std::string_view value;   // the value's name in the usage ("N"); empty: a switch, no value
  std::string_view help;    // its line(s) in the usage ('\n' starts a continuation line)
  bool repeatable = false;  // may be given more than once (--set): every value is kept
  Check check = nullptr;    // nullptr: any value
};

struct Command;

/// What the parser read: the flags given (with their values, in order) and the positionals.
class Args {
 public:
  /// The command that was parsed.
  [[nodiscard]] const Command& command() const { return *command_; }
  /// True when the flag was given.
  [[nodiscard]] bool has(std::string_view flag) const;
  /// The value of a flag given once ("" when not given, or a switch).
  [[nodiscard]] std::string value(std::string_view flag) const;
  /// Every value of a repeatable flag, in the order given.
  [[nodiscard]] std::vector<std::string> values(std::string_view flag) const;
  [[nodiscard]] const std::vector<std::string>& positional() const { return positional_; }
  /// "forcelab", "forcelab sweep": how messages about this command start.
  [[nodiscard]] std::string who() const;

 private:
  friend std::optional<Args> parse(const Command&, std::span<char* const>, std::string&);
  const Command* command_ = nullptr;
  std::vector<std::pair<std::string_view, std::string>> given_;  // flag name (the table's), value
  std::vector<std::string> positional_;
};

/// A subcommand: its name, what selects it, its flags, its positionals, and what runs it.
struct Command {
  std::string_view name;        // the first argument ("compare"); empty: the program itself
  std::string_view mode;        // a switch that also selects this command ("--merge"); empty: none
  std::string_view synopsis;    // the usage's first lines, after "usage: "
  std::string_view positional;  // the positionals' name in messages ("RUN"); empty: none allowed
  int min_positional = 0, max_positional = 0;  // max -1: any number
  std::span<const Flag> flags;
  std::string_view epilog;  // the usage's closing text (may be empty)
  int (*run)(const Args& args) = nullptr;
};

/// Parses `argv` (the arguments after the command's name; with a mode, the mode switch is among
/// them) against the command's table. nullopt with `err` (one line, without the "forcelab:"
/// prefix) on a parse error. --help is not handled here (dispatch does it).
std::optional<Args> parse(const Command& c, std::span<char* const> argv, std::string& err);

/// The command's usage text, from its table: synopsis, each flag with its help, epilog.
std::string usage(const Command& c);

/// Of `names`, the one nearest to `given` (edit distance at most 2, or `given` a prefix of it);
/// empty when none is that near.
std::string_view nearest(std::string_view given, std::span<const std::string_view> names);

/// Runs the command `argv` names (the first command whose name is argv[1] and whose mode switch,
/// if any, is among the arguments; else the one without a name): prints its usage for --help or
/// -h, a parse error as one line with exit status 2, or returns what its run function returns.
int dispatch(std::span<const Command* const> commands, int argc, char** argv);

/// Prints "WHO: MSG" on stderr as one line (control characters escaped, as every message).
void say(const Args& a, const std::string& msg);
/// say(), then exit status 2 (invalid input) or 1 (anything else), for `return fail(...)`.
int invalid(const Args& a, const std::string& msg);
int failure(const Args& a, const std::string& msg);

/// "found 'V'; allowed ALLOWED", V shortened: what a Check returns for a value it refuses.
std::string refused(std::string_view v, std::string_view allowed);

// Checks shared by the commands' tables.
std::string fileName(std::string_view v);    // a non-empty path
std::string folderName(std::string_view v);  // a non-empty path (an output folder)
std::string pngFile(std::string_view v);     // a file name ending in .png
std::string jobCount(std::string_view v);    // a number of worker threads in 1..4096

}  // namespace forcelab::app::cli
