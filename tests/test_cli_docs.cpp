// SPDX-License-Identifier: GPL-3.0-or-later
// The generated manual and completions (cli/docgen.cpp, in build/share/) and
// the examples at the end of each --help, checked against the real dcurves
// executable's --help, not against the generator's own view of the CLI.
#include "testing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace dcurves::testing;

fs::path share_dir() { return fs::path(DCURVES_BINARY_DIR) / "share"; }
fs::path man_dir() { return share_dir() / "man" / "man1"; }
fs::path bash_file() { return share_dir() / "bash-completion" / "completions" / "dcurves"; }
fs::path zsh_file() { return share_dir() / "zsh" / "site-functions" / "_dcurves"; }
fs::path fish_file() { return share_dir() / "fish" / "vendor_completions.d" / "dcurves.fish"; }

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> r;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) r.push_back(l);
  return r;
}

// `dcurves COMMAND --help` ("" for the top level), run once per command.
std::string help(const std::string& command) {
  static std::map<std::string, std::string> cache;
  if (const auto it = cache.find(command); it != cache.end()) return it->second;
  std::string out;
  const int rc = run_command(quote(cli_path().string()) + (command.empty() ? "" : " " + command) + " --help", &out);
  EXPECT_EQ(rc, 0) << command << ": " << out;
  return cache[command] = out;
}

[[maybe_unused]] bool is_vision(const std::string& c) {
  return c == "vectorize" || c == "sample-colors" || c == "abstract" || c == "simplify-video" ||
         c == "watercolor" || c == "intrinsic" || c == "relight";
}

// The commands of `dcurves --help` ("Subcommands:" section).
std::vector<std::string> commands() {
  std::vector<std::string> r;
  bool in = false;
  for (const std::string& l : lines_of(help(""))) {
    if (l == "Subcommands:") {
      in = true;
      continue;
    }
    if (!in) continue;
    if (l.empty() || l[0] != ' ') break;
    const std::size_t a = l.find_first_not_of(' ');
    if (a != 2) continue;  // a wrapped description
    r.push_back(l.substr(2, l.find(' ', 2) - 2));
  }
  return r;
}

// The commands that have pages: the vision ones only where the plugin is built.
std::vector<std::string> documented_commands() {
  std::vector<std::string> r;
  for (const std::string& c : commands()) {
#ifndef DCURVES_DOCS_VISION
    if (is_vision(c)) continue;
#endif
    r.push_back(c);
  }
  return r;
}

// The option names of a --help: the first field of lines "  -x,--xyz ...".
std::vector<std::string> help_options(const std::string& text) {
  std::vector<std::string> r;
  for (const std::string& l : lines_of(text)) {
    if (l.size() < 3 || l.compare(0, 3, "  -") != 0) continue;
    std::string first = l.substr(2, l.find(' ', 2) - 2);
    std::istringstream names(first);
    for (std::string n; std::getline(names, n, ',');) r.push_back(n);
  }
  return r;
}

std::vector<std::string> long_options(const std::string& text) {
  std::vector<std::string> r;
  for (const std::string& n : help_options(text))
    if (n.starts_with("--")) r.push_back(n);
  return r;
}

// A name as roff writes it: every '-' as \-.
std::string roff_name(const std::string& n) {
  std::string r;
  for (char c : n) r += c == '-' ? std::string("\\-") : std::string(1, c);
  return r;
}

TEST(CliDocs, CommandsAreFound) {
  const std::vector<std::string> c = commands();
  for (const char* want : {"info", "validate", "convert", "keyframe", "render", "animate"})
    EXPECT_NE(std::find(c.begin(), c.end(), want), c.end()) << want;
}

TEST(CliDocs, EveryHelpEndsWithExamples) {
  std::vector<std::string> all = commands();
  all.insert(all.begin(), "");
  for (const std::string& c : all) {
#ifndef DCURVES_DOCS_VISION
    if (is_vision(c)) continue;  // run by the plugin, which is not built
#endif
    const std::vector<std::string> l = lines_of(help(c));
    const auto at = std::find(l.begin(), l.end(), "Examples:");
    ASSERT_NE(at, l.end()) << "dcurves " << c << " --help has no Examples section";
    int examples = 0;
    for (auto it = at + 1; it != l.end(); ++it) {
      if (it->empty()) continue;
      EXPECT_TRUE(it->starts_with("  ")) << c << ": a line after the examples: " << *it;
      examples += it->find("dcurves ") != std::string::npos && it->find('#') != std::string::npos;
      examples += it->find_first_not_of(' ') == 2 && it->find('#') == std::string::npos;  // WHAT on the next line
    }
    EXPECT_GE(examples, 2) << c;
  }
}

// The options the examples use exist.
TEST(CliDocs, ExamplesUseRealOptions) {
  std::vector<std::string> all = commands();
  all.insert(all.begin(), "");
  for (const std::string& c : all) {
#ifndef DCURVES_DOCS_VISION
    if (is_vision(c)) continue;
#endif
    const std::string h = help(c);
    const auto at = h.find("\nExamples:\n");
    ASSERT_NE(at, std::string::npos) << c;
    for (const std::string& l : lines_of(h.substr(at))) {
      // Each "dcurves CMD ..." in the line, up to '#', '|', '&&' or '>'.
      std::istringstream words(l.substr(0, l.find('#')));
      std::string cmd;
      bool after_dcurves = false;
      for (std::string w; words >> w;) {
        if (w == "|" || w == "&&" || w == ">" || w == ";") cmd.clear(), after_dcurves = false;
        else if (w == "dcurves") after_dcurves = true;
        else if (after_dcurves && cmd.empty()) cmd = w;
        else if (!cmd.empty() && w.size() > 1 && w[0] == '-') {
          const std::vector<std::string> known = help_options(help(cmd));
          EXPECT_NE(std::find(known.begin(), known.end(), w), known.end())
              << "dcurves " << c << " --help: example `" << l << "` uses " << w << ", not an option of " << cmd;
        }
      }
    }
  }
}

TEST(CliDocs, EveryCommandHasAManPage) {
  EXPECT_TRUE(fs::exists(man_dir() / "dcurves.1"));
  for (const std::string& c : documented_commands())
    EXPECT_TRUE(fs::exists(man_dir() / ("dcurves-" + c + ".1"))) << c;
}

// Every long option of `dcurves CMD --help` is an option tag of the page, and
// the page has the usual sections and the examples.
TEST(CliDocs, ManPagesListEveryOption) {
  std::vector<std::string> all = documented_commands();
  all.insert(all.begin(), "");
  for (const std::string& c : all) {
    const fs::path page = man_dir() / (c.empty() ? "dcurves.1" : "dcurves-" + c + ".1");
    ASSERT_TRUE(fs::exists(page)) << page;
    const std::string text = read_text(page);
    for (const char* section : {".TH ", ".SH NAME\n", ".SH SYNOPSIS\n", ".SH DESCRIPTION\n", ".SH OPTIONS\n",
                                ".SH EXAMPLES\n", ".SH SEE ALSO\n"})
      EXPECT_NE(text.find(section), std::string::npos) << page << " lacks " << section;
    for (const std::string& o : long_options(help(c)))
      EXPECT_NE(text.find("\\fB" + roff_name(o) + "\\fR"), std::string::npos) << page << " lacks " << o;
    if (!c.empty()) {
      EXPECT_NE(text.find(".B dcurves " + roff_name(c) + "\n"), std::string::npos) << page;
    }
  }
}

// Each page formats without a warning (groff -ww: all warnings), and man
// shows it.
TEST(CliDocs, ManPagesFormatWithoutWarnings) {
  if (!have_program("groff")) GTEST_SKIP() << "groff is not installed";
  for (const auto& e : fs::directory_iterator(man_dir())) {
    std::string out;
    EXPECT_EQ(run_command("groff -man -ww -z -Tutf8 " + quote(e.path().string()) + " 2>&1", &out), 0) << out;
    EXPECT_EQ(out, "") << e.path();
    if (have_program("man")) {
      const std::string cmd = "MANWIDTH=80 man --warnings -l -Tutf8 " + quote(e.path().string()) + " 2>&1 >/dev/null";
      EXPECT_EQ(run_command(cmd, &out), 0) << out;
      EXPECT_EQ(out, "") << e.path();
    }
  }
}

// bash: complete -F _dcurves, driven as bash drives it.
std::vector<std::string> bash_complete(const std::vector<std::string>& words) {
  std::string array;
  for (const std::string& w : words) array += " " + quote(w);
  const std::string script = "source " + quote(bash_file().string()) + "; COMP_WORDS=(" + array +
                             "); COMP_CWORD=" + std::to_string(words.size() - 1) +
                             "; _dcurves; printf '%s\\n' \"${COMPREPLY[@]}\"";
  std::string out;
  EXPECT_EQ(run_command("bash --norc --noprofile -c " + quote(script), &out), 0) << out;
  std::vector<std::string> r;
  for (const std::string& l : lines_of(out))
    if (!l.empty()) r.push_back(l);
  return r;
}

TEST(CliDocs, BashCompletion) {
  if (!have_program("bash")) GTEST_SKIP() << "bash is not installed";
  ASSERT_TRUE(fs::exists(bash_file()));
  using V = std::vector<std::string>;
  EXPECT_EQ(bash_complete({"dcurves", "ren"}), V{"render"});
  EXPECT_EQ(bash_complete({"dcurves", "render", "--wi"}), V{"--width"});
  EXPECT_EQ(bash_complete({"dcurves", "render", "in.svg", "--renderer", "mu"}), V{"multigrid"});
  EXPECT_EQ(bash_complete({"dcurves", "-"}), (V{"-h", "--help", "-V", "--version"}));
  EXPECT_EQ(bash_complete({"dcurves", "render", "--width", ""}), V{});  // a number
  // Every command, and every long option of each command.
  const V listed = bash_complete({"dcurves", ""});
  for (const std::string& c : documented_commands()) {
    EXPECT_NE(std::find(listed.begin(), listed.end(), c), listed.end()) << c;
    const V opts = bash_complete({"dcurves", c, "--"});
    for (const std::string& o : long_options(help(c)))
      EXPECT_NE(std::find(opts.begin(), opts.end(), o), opts.end()) << c << " " << o;
  }
  // Arguments are file names.
  const fs::path dir = temp_dir();
  write_text(dir / "drawing.svg", "");
  const V files = bash_complete({"dcurves", "render", (dir / "draw").string()});
  EXPECT_EQ(files, V{(dir / "drawing.svg").string()});
}

// Quotes balance in a shell text: '...' (no escapes inside) and "..."
// (backslash escapes), outside comments.
bool sh_quotes_balance(const std::string& text, bool fish) {
  char q = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (q == 0) {
      if (c == '#' && (i == 0 || text[i - 1] == '\n' || text[i - 1] == ' ')) i = text.find('\n', i);
      else if (c == '\\') ++i;
      else if (c == '\'' || c == '"') q = c;
      if (i == std::string::npos) break;
    } else if (c == q) {
      q = 0;
    } else if (c == '\\' && (q == '"' || fish)) {
      ++i;  // fish escapes \' and \\ inside '...'
    }
  }
  return q == 0;
}

TEST(CliDocs, ZshCompletion) {
  ASSERT_TRUE(fs::exists(zsh_file()));
  const std::string text = read_text(zsh_file());
  EXPECT_TRUE(text.starts_with("#compdef dcurves\n"));
  if (have_program("zsh")) {
    std::string out;
    EXPECT_EQ(run_command("zsh -n " + quote(zsh_file().string()) + " 2>&1", &out), 0) << out;
  } else {
    // zsh is not installed: check the structure only.
    EXPECT_TRUE(sh_quotes_balance(text, false));
    EXPECT_EQ(std::count(text.begin(), text.end(), '{'), std::count(text.begin(), text.end(), '}'));
  }
  for (const std::string& c : documented_commands()) {
    std::string fn = "_dcurves_" + c;
    std::replace(fn.begin(), fn.end(), '-', '_');
    EXPECT_NE(text.find("\n" + fn + "() {\n"), std::string::npos) << fn;
    EXPECT_NE(text.find("\n        " + c + ") " + fn + " ;;\n"), std::string::npos) << c;
    EXPECT_NE(text.find("\n    '" + c + ":"), std::string::npos) << c;
    // Each long option in the command's function.
    const std::size_t a = text.find("\n" + fn + "() {\n"), b = text.find("\n}\n", a);
    const std::string body = text.substr(a, b - a);
    for (const std::string& o : long_options(help(c)))
      EXPECT_TRUE(body.find(o + "[") != std::string::npos || body.find(o + "=[") != std::string::npos ||
                  body.find(o + "}") != std::string::npos || body.find(o + "=}") != std::string::npos)
          << c << " " << o;
  }
}

TEST(CliDocs, FishCompletion) {
  ASSERT_TRUE(fs::exists(fish_file()));
  const std::string text = read_text(fish_file());
  if (have_program("fish")) {
    std::string out;
    EXPECT_EQ(run_command("fish -n " + quote(fish_file().string()) + " 2>&1", &out), 0) << out;
  } else {
    // fish is not installed: check the structure only.
    EXPECT_TRUE(sh_quotes_balance(text, true));
    for (const std::string& l : lines_of(text)) {
      if (!l.empty() && l[0] != '#') {
        EXPECT_TRUE(l.starts_with("complete -c dcurves ")) << l;
      }
    }
  }
  const std::vector<std::string> lines = lines_of(text);
  for (const std::string& c : documented_commands()) {
    EXPECT_NE(text.find("-n '__fish_use_subcommand' -a '" + c + "' -d '"), std::string::npos) << c;
    const std::string cond = "complete -c dcurves -n '__fish_seen_subcommand_from " + c + "'";
    for (const std::string& o : long_options(help(c)))
      EXPECT_TRUE(std::any_of(lines.begin(), lines.end(), [&](const std::string& l) {
        return l.starts_with(cond + " ") && l.find(" -l " + o.substr(2) + " ") != std::string::npos;
      })) << c << " " << o;
  }
}

// `cmake --install --component doc` puts the pages and completions in place.
TEST(CliDocs, Installed) {
  const fs::path prefix = temp_dir() / "prefix";
  std::string out;
  ASSERT_EQ(run_command(quote(DCURVES_CMAKE) + " --install " + quote(DCURVES_BINARY_DIR) + " --prefix " +
                            quote(prefix.string()) + " --component doc 2>&1",
                        &out),
            0)
      << out;
  const fs::path data = prefix / DCURVES_INSTALL_DATADIR, man = prefix / DCURVES_INSTALL_MANDIR / "man1";
  EXPECT_TRUE(fs::exists(data / "bash-completion/completions/dcurves"));
  EXPECT_TRUE(fs::exists(data / "zsh/site-functions/_dcurves"));
  EXPECT_TRUE(fs::exists(data / "fish/vendor_completions.d/dcurves.fish"));
  EXPECT_TRUE(fs::exists(man / "dcurves.1"));
  for (const std::string& c : documented_commands()) EXPECT_TRUE(fs::exists(man / ("dcurves-" + c + ".1"))) << c;
  EXPECT_FALSE(fs::exists(prefix / "bin")) << "the doc component installs only the documentation";
}

}  // namespace
