// The one argument helper of every command (apps/command_line.hpp): strict numbers,
// unknown options and missing values refused by name, --help, positional arguments,
// and the exit codes every command shares.
#include <gtest/gtest.h>

#include <sstream>

#include "apps/command_line.hpp"

namespace gouge::testing {
namespace {

using namespace apps;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CommandLine, NumbersAreStrict) {
  EXPECT_EQ(parse_integer("--threads", "12", 1, 256), 12);
  for (const char* bad : {"", "1.5", "12 ", " 12", "0x10", "1e2", "two", "99999999999999999999"})
    EXPECT_NE(error_of([&] { parse_integer("--threads", bad, 1, 256); }).find("not an integer in [1, 256]"),
              std::string::npos)
        << "'" << bad << "'";
  EXPECT_EQ(error_of([&] { parse_integer("--threads", "257", 1, 256); }),
            "--threads 257: out of range: allowed [1, 256]");
  EXPECT_DOUBLE_EQ(parse_number("--width", "2.5e-1", 0, 1), 0.25);
  for (const char* bad : {"", "0.5x", "nan", "inf", "1e999", "--1"})
    EXPECT_NE(error_of([&] { parse_number("--width", bad, 0, 1); }).find("not a number"), std::string::npos) << bad;
  EXPECT_NE(error_of([&] { parse_number("--width", "2", 0, 1); }).find("--width 2: out of range: allowed [0, 1]"),
            std::string::npos);
}

TEST(CommandLine, OptionsPositionalsAndHelp) {
  std::string output;
  bool quiet = false;
  CommandLine c;
  c.name = "demo";
  c.synopsis = {"FILE [--output DIR]", "  [--quiet]"};
  c.positional = "input file";
  c.options = {{"--output", "DIR", "where", [&](const std::string& v) { output = v; }},
               {"--quiet", "", "say less", [&](const std::string&) { quiet = true; }}};
  std::vector<std::string> args{"demo", "in.h5", "--output", "out", "--quiet"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  parse_arguments(c, static_cast<int>(argv.size()), argv.data());
  EXPECT_EQ(c.positionals, std::vector<std::string>{"in.h5"});
  EXPECT_EQ(output, "out");
  EXPECT_TRUE(quiet);
  EXPECT_FALSE(c.help);
  EXPECT_EQ(c.text, "demo in.h5 --output out --quiet");

  const auto parse = [&](std::vector<std::string> a) {
    CommandLine d = c;
    d.positionals.clear();
    std::vector<char*> v;
    for (auto& s : a) v.push_back(s.data());
    return error_of([&] { parse_arguments(d, static_cast<int>(v.size()), v.data()); });
  };
  EXPECT_NE(parse({"demo", "--bogus"}).find("unknown option '--bogus'"), std::string::npos);
  EXPECT_NE(parse({"demo", "--output"}).find("--output needs a value (DIR)"), std::string::npos);
  EXPECT_NE(parse({"demo", "a", "b"}).find("more than one input file given ('a', 'b')"), std::string::npos);

  const std::string text = usage(c);
  EXPECT_NE(text.find("usage: gouge demo FILE [--output DIR]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("                  [--quiet]\n"), std::string::npos) << text;
  for (const char* flag : {"--output DIR", "--quiet", "--help"}) EXPECT_NE(text.find(flag), std::string::npos) << flag;
}

TEST(CommandLine, ExitCodesAreTheSameForEveryCommand) {
  std::ostringstream err;
  EXPECT_EQ(run_command(
                "demo", [] { return 0; }, err),
            exit_done);
  EXPECT_EQ(run_command(
                "demo", []() -> int { throw io::InputError("parameter", "Time step", "2", "too large"); }, err),
            exit_bad_input);
  EXPECT_EQ(run_command(
                "demo", []() -> int { throw StoppedError("diverged"); }, err),
            exit_stopped);
  EXPECT_EQ(run_command(
                "demo", []() -> int { throw std::runtime_error("disk full"); }, err),
            exit_failed);
  EXPECT_EQ(err.str(),
            "gouge demo: parameter 'Time step' = 2: too large\n"
            "gouge demo: stopped: diverged\n"
            "gouge demo: error: disk full\n");
}

}  // namespace
}  // namespace gouge::testing
