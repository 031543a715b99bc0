// SPDX-License-Identifier: GPL-3.0-or-later
// dcurves_docgen OUTDIR: writes the man pages and the shell completions of
// the dcurves command from the CLI's own definitions (the add_* functions of
// commands.h and the examples of examples.h), at build time; not installed.
//   OUTDIR/man/man1/dcurves.1, dcurves-COMMAND.1   roff man(7)
//   OUTDIR/bash-completion/completions/dcurves     bash
//   OUTDIR/zsh/site-functions/_dcurves             zsh
//   OUTDIR/fish/vendor_completions.d/dcurves.fish  fish
// The output depends on nothing but the definitions: no timestamps (the
// date is DCURVES_MANUAL_DATE, fixed with the version).
#include "app.h"
#include "commands.h"
#include "examples.h"
#include "vision_commands.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef DCURVES_VERSION
#define DCURVES_VERSION "unknown"
#endif
#ifndef DCURVES_DESCRIPTION
#define DCURVES_DESCRIPTION "Diffusion curves toolkit"
#endif
#ifndef DCURVES_MANUAL_DATE
#define DCURVES_MANUAL_DATE ""
#endif

namespace fs = std::filesystem;

namespace {

using Commands = std::vector<const CLI::App*>;

// Text lines joined by spaces (help texts are wrapped for a terminal).
std::string join_lines(const std::string& s) {
  std::string r;
  for (char c : s) r += c == '\n' ? ' ' : c;
  return r;
}

// The first clause of a help text: up to the first '. ' (or ':' and ';'
// when `clause`) outside parentheses, without a final '.'.
std::string summary(const std::string& text, bool clause) {
  const std::string s = join_lines(text);
  int depth = 0;
  std::size_t end = s.size();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '(') ++depth;
    if (c == ')') depth = std::max(0, depth - 1);
    if (depth) continue;
    if ((c == '.' && (i + 1 == s.size() || s[i + 1] == ' ')) || (clause && (c == ':' || c == ';'))) {
      end = i;
      break;
    }
  }
  // A clause too short to say much ("Assisted tracing (...)"): the sentence.
  if (clause && end < 40) return summary(text, false);
  return s.substr(0, end);
}

// At most `n` bytes, cut at a space (never inside a UTF-8 character), "..." added.
std::string shorten(const std::string& s, std::size_t n) {
  if (s.size() <= n) return s;
  std::size_t cut = s.rfind(' ', n - 3);
  if (cut == std::string::npos || cut == 0) cut = n - 3;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  return s.substr(0, cut) + "...";
}

// ---- roff ----

// Text for a roff text line: backslash, hyphens (\-, so that they can be
// searched and copied), non-ASCII characters (\[uXXXX]); a leading '.' or
// '\'' is made text by \&.
std::string roff(const std::string& s) {
  std::string r;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '\\') {
      r += "\\e";
    } else if (c == '-') {
      r += "\\-";
    } else if (c < 0x80) {
      r += char(c);
    } else {
      // Decode one UTF-8 sequence.
      int len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
      unsigned cp = len == 1 ? '?' : c & (0x3F >> (len - 1));
      for (int k = 1; k < len && i + 1 < s.size(); ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[++i]) & 0x3F);
      char buf[16];
      std::snprintf(buf, sizeof buf, "\\[u%04X]", cp);
      r += buf;
    }
  }
  if (!r.empty() && (r[0] == '.' || r[0] == '\'')) r.insert(0, "\\&");
  return r;
}

std::string upper(std::string s) {
  for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// A help text as roff: runs of lines are filled paragraphs; lines that
// start with a space (tables in the help) are kept as they are (.nf).
std::string roff_paragraphs(const std::string& text) {
  std::istringstream in(text);
  std::string line, out, para;
  bool verbatim = false;
  auto flush = [&] {
    if (!para.empty()) out += roff(para) + "\n", para.clear();
  };
  while (std::getline(in, line)) {
    const bool pre = !line.empty() && line[0] == ' ';
    if (pre != verbatim) {
      flush();
      out += pre ? ".PP\n.nf\n" : ".fi\n.PP\n";
      verbatim = pre;
    }
    if (pre)
      out += roff(line) + "\n";
    else
      para += (para.empty() ? "" : " ") + line;
  }
  flush();
  if (verbatim) out += ".fi\n";
  return out;
}

bool is_flag(const CLI::Option* o) { return o->get_expected_max() == 0; }
bool is_positional(const CLI::Option* o) { return !o->nonpositional(); }
bool many(const CLI::Option* o) { return o->get_expected_max() > 1; }

// An option's type name split: "INT:[1 - 65536]" -> {"INT", "[1 - 65536]"}.
std::pair<std::string, std::string> type_parts(const CLI::Option* o) {
  const std::string t = o->get_type_name();
  const std::size_t colon = t.find(':');
  if (colon == std::string::npos) return {t, ""};
  return {t.substr(0, colon), t.substr(colon + 1)};
}

// The values of an IsMember check ("{a,b,c}"), else empty.
std::vector<std::string> choices(const CLI::Option* o) {
  const std::string v = type_parts(o).second;
  std::vector<std::string> r;
  if (v.size() < 2 || v.front() != '{' || v.back() != '}') return r;
  std::string item;
  for (char c : v.substr(1, v.size() - 2)) {
    if (c == ',') r.push_back(item), item.clear();
    else item += c;
  }
  r.push_back(item);
  return r;
}

// The value of an option as shown: a set, FILE, or the type name.
std::string value_label(const CLI::Option* o) {
  const auto [type, check] = type_parts(o);
  if (!check.empty() && (check.front() == '{' || check == "FILE" || check == "DIR")) return check;
  return type;
}

// Options whose value is a file name: an existing-file check, --output, or
// a description that speaks of a file; other text values have no completion.
bool takes_file(const CLI::Option* o) {
  if (is_flag(o) || !choices(o).empty()) return false;
  const auto [type, check] = type_parts(o);
  if (check == "FILE" || check == "DIR" || check == "PATH(existing)") return true;
  if (type != "TEXT" && !type.empty()) return false;
  std::string d = o->get_description();
  for (char& c : d) c = char(std::tolower(static_cast<unsigned char>(c)));
  const std::vector<std::string> l = o->get_lnames();
  return std::find(l.begin(), l.end(), "output") != l.end() || d.find("file") != std::string::npos;
}

std::vector<std::string> long_names(const CLI::Option* o) {
  std::vector<std::string> r;
  for (const std::string& l : o->get_lnames()) r.push_back("--" + l);
  return r;
}
std::vector<std::string> short_names(const CLI::Option* o) {
  std::vector<std::string> r;
  for (const std::string& s : o->get_snames()) r.push_back("-" + s);
  return r;
}
std::vector<std::string> all_names(const CLI::Option* o) {
  std::vector<std::string> r = short_names(o);
  for (const std::string& l : long_names(o)) r.push_back(l);
  return r;
}

std::vector<const CLI::Option*> options_of(const CLI::App* a, bool positionals) {
  std::vector<const CLI::Option*> r;
  for (const CLI::Option* o : a->get_options())
    if (!o->get_group().empty() && is_positional(o) == positionals) r.push_back(o);  // not hidden
  return r;
}

std::string page_name(const CLI::App* sub) { return sub ? "dcurves-" + sub->get_name() : "dcurves"; }

// The common header of every generated file, in the comment syntax `c`.
std::string generated(const char* c) {
  return std::string(c) + " Generated by dcurves_docgen (cli/docgen.cpp) from the definitions of the\n" + c +
         " dcurves " DCURVES_VERSION " command line; do not edit.\n";
}

// `.TP` entry of one option.
std::string roff_option(const CLI::Option* o) {
  std::string tag;
  if (is_positional(o)) {
    tag = "\\fI" + roff(o->get_name(true)) + "\\fR" + (many(o) ? "\\ ..." : "");
  } else {
    for (const std::string& n : all_names(o)) tag += (tag.empty() ? "" : ", ") + ("\\fB" + roff(n) + "\\fR");
    if (!is_flag(o)) tag += " \\fI" + roff(value_label(o)) + "\\fR" + (many(o) ? "\\ ..." : "");
  }
  std::string desc = join_lines(o->get_description());
  std::vector<std::string> notes;
  if (const std::string check = type_parts(o).second; !check.empty() && check.front() == '[') {
    // range(): "[A - B]", then odd_number()'s ":ODD" where both check
    std::string r = check.substr(1, check.find(']') - 1);
    if (const auto d = r.find(" - "); d != std::string::npos) r = r.substr(0, d) + " to " + r.substr(d + 3);
    notes.push_back("Range: " + r + (check.find(":ODD") != std::string::npos ? ", odd." : "."));
  }
  if (!o->get_default_str().empty()) notes.push_back("Default: " + o->get_default_str() + ".");
  if (o->get_required() && !is_positional(o)) notes.push_back("Required.");
  std::vector<std::string> ex;
  for (const CLI::Option* x : o->get_excludes()) ex.push_back(x->get_name());
  std::sort(ex.begin(), ex.end());
  if (!ex.empty()) {
    std::string n = "Not with";
    for (std::size_t i = 0; i < ex.size(); ++i) n += (i ? ", " : " ") + ex[i];
    notes.push_back(n + ".");
  }
  if (!desc.empty() && desc.back() != '.') desc += '.';
  for (const std::string& n : notes) desc += (desc.empty() ? "" : " ") + n;
  return ".TP\n" + tag + "\n" + roff(desc) + "\n";
}

std::string roff_examples(const std::string& command) {
  std::string out;
  for (const dcurves::cli::Example& e : dcurves::cli::examples_of(command))
    out += ".TP\n\\fB" + roff(e.line) + "\\fR\n" + roff(e.what) + ".\n";
  return out.empty() ? out : ".SH EXAMPLES\n" + out;
}

const char* kExitStatus =
    ".SH EXIT STATUS\n"
    ".TP\n0\nSuccess (also for \\fB\\-\\-help\\fR and \\fB\\-\\-version\\fR).\n"
    ".TP\n1\nBad input or failed work; the message names the file and the problem.\n"
    ".TP\n2\nUsage error: an unknown command or option, or a missing or invalid argument.\n";

std::string see_also(const Commands& commands, const CLI::App* self) {
  std::vector<std::string> pages;
  for (const CLI::App* s : commands)
    if (s != self) pages.push_back(page_name(s));
  std::sort(pages.begin(), pages.end());
  if (self) pages.insert(pages.begin(), "dcurves");
  std::string out = ".SH SEE ALSO\n";
  for (std::size_t i = 0; i < pages.size(); ++i)
    out += ".BR " + roff(pages[i]) + " (1)" + (i + 1 < pages.size() ? "," : "") + "\n";
  return out;
}

std::string th(const std::string& page) {
  return ".TH " + roff(upper(page)) + " 1 \"" DCURVES_MANUAL_DATE "\" \"dcurves " DCURVES_VERSION
         "\" \"dcurves manual\"\n";
}

// The lower-case start of a NAME line ("Render ..." -> "render ...").
std::string name_line(std::string s) {
  if (s.size() > 1 && std::isupper(static_cast<unsigned char>(s[0])) &&
      std::islower(static_cast<unsigned char>(s[1])))
    s[0] = char(std::tolower(static_cast<unsigned char>(s[0])));
  return s;
}

std::string command_page(const CLI::App* sub, const Commands& commands) {
  const std::string name = sub->get_name();
  std::string out = generated(".\\\"") + th(page_name(sub));
  out += ".SH NAME\n" + roff(page_name(sub)) + " \\- " + roff(name_line(summary(sub->get_description(), true))) + "\n";
  out += ".SH SYNOPSIS\n.B dcurves " + roff(name) + "\n[\\fIOPTIONS\\fR]";
  for (const CLI::Option* p : options_of(sub, true)) {
    std::string a = "\\fI" + roff(p->get_name(true)) + "\\fR" + (many(p) ? "\\ ..." : "");
    out += " " + (p->get_required() ? a : "[" + a + "]");
  }
  out += "\n.SH DESCRIPTION\n" + roff_paragraphs(sub->get_description());
  out += ".SH OPTIONS\n";
  for (const CLI::Option* p : options_of(sub, true)) out += roff_option(p);
  for (const CLI::Option* o : options_of(sub, false)) out += roff_option(o);
  out += kExitStatus + roff_examples(name) + see_also(commands, sub);
  return out;
}

// The executable's description (app.h) without "dcurves VERSION - ", on one line.
std::string top_description() {
  std::string d = dcurves::cli::kDescription;
  d = d.substr(d.find(" - ") + 3);
  for (char& c : d)
    if (c == '\n') c = ' ';
  return d;
}

std::string top_page(const CLI::App& app, const Commands& commands) {
  std::string out = generated(".\\\"") + th("dcurves");
  out += ".SH NAME\ndcurves \\- " + roff(name_line(DCURVES_DESCRIPTION)) + "\n";
  out += ".SH SYNOPSIS\n.B dcurves\n\\fICOMMAND\\fR [\\fIOPTIONS\\fR] [\\fIARGUMENTS\\fR]\n.br\n";
  out += ".B dcurves\n\\fB\\-h\\fR | \\fB\\-V\\fR\n";
  out += ".SH DESCRIPTION\n" + roff("D" + top_description().substr(1)) + "\n";
  out += ".PP\nEach command has its own page, \\fBdcurves\\-\\fR\\fICOMMAND\\fR(1), and its own "
         "\\fB\\-\\-help\\fR.\n";
  out += ".SH COMMANDS\n";
  for (const CLI::App* s : commands)
    out += ".TP\n.B " + roff(s->get_name()) + "\n" + roff(summary(s->get_description(), true)) + ".\n";
  out += ".SH OPTIONS\n";
  for (const CLI::Option* o : options_of(&app, false)) out += roff_option(o);
  out += ".SH ENVIRONMENT\n.TP\n.B DCURVES_THREADS\nThe worker threads of \\fB\\-\\-threads 0\\fR "
         "(the default: all cores).\n";
  out += kExitStatus + roff_examples("") + see_also(commands, nullptr);
  return out;
}

// ---- completions ----

// Inside single quotes in sh (bash, zsh): ' as '\''.
std::string sh_quote(const std::string& s) {
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string r;
  for (std::size_t i = 0; i < v.size(); ++i) r += (i ? sep : "") + v[i];
  return r;
}

std::string option_summary(const CLI::Option* o) { return shorten(summary(o->get_description(), false), 80); }

std::string bash(const CLI::App& app, const Commands& commands) {
  std::vector<std::string> names;
  for (const CLI::App* s : commands) names.push_back(s->get_name());
  std::vector<std::string> top;
  for (const CLI::Option* o : options_of(&app, false))
    for (const std::string& n : all_names(o)) top.push_back(n);
  std::string out = generated("#");
  out +=
      "# bash completion for dcurves: commands, then each command's options and\n"
      "# their values; file names for the arguments.\n"
      "_dcurves() {\n"
      "  local cur prev cmd i opts\n"
      "  COMPREPLY=()\n"
      "  cur=${COMP_WORDS[COMP_CWORD]}\n"
      "  prev=\n"
      "  ((COMP_CWORD > 0)) && prev=${COMP_WORDS[COMP_CWORD - 1]}\n"
      "  # --opt=VALUE: COMP_WORDBREAKS makes '=' a word of its own.\n"
      "  if [[ $cur == = ]]; then cur=; fi\n"
      "  if [[ $prev == = ]] && ((COMP_CWORD > 1)); then prev=${COMP_WORDS[COMP_CWORD - 2]}; fi\n"
      "  cmd=\n"
      "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
      "    case ${COMP_WORDS[i]} in\n"
      "      -*) ;;\n"
      "      *) cmd=${COMP_WORDS[i]}; break ;;\n"
      "    esac\n"
      "  done\n"
      "  if [[ -z $cmd ]]; then\n"
      "    if [[ $cur == -* ]]; then\n"
      "      mapfile -t COMPREPLY < <(compgen -W " + sh_quote(join(top, " ")) + " -- \"$cur\")\n"
      "    else\n"
      "      mapfile -t COMPREPLY < <(compgen -W " + sh_quote(join(names, " ")) + " -- \"$cur\")\n"
      "    fi\n"
      "    return 0\n"
      "  fi\n"
      "  case $cmd in\n";
  for (const CLI::App* s : commands) {
    std::vector<std::string> opts, files, none;
    std::vector<std::pair<std::string, std::vector<std::string>>> sets;
    for (const CLI::Option* o : options_of(s, false)) {
      const std::vector<std::string> n = all_names(o);
      opts.insert(opts.end(), n.begin(), n.end());
      if (is_flag(o)) continue;
      if (!choices(o).empty()) sets.emplace_back(join(n, "|"), choices(o));
      else if (takes_file(o)) files.insert(files.end(), n.begin(), n.end());
      else none.insert(none.end(), n.begin(), n.end());
    }
    std::string cases;
    for (const auto& [pattern, values] : sets)
      cases += "        " + pattern + ") mapfile -t COMPREPLY < <(compgen -W " + sh_quote(join(values, " ")) +
               " -- \"$cur\"); return 0 ;;\n";
    if (!files.empty())
      cases += "        " + join(files, "|") + ") mapfile -t COMPREPLY < <(compgen -f -- \"$cur\"); return 0 ;;\n";
    if (!none.empty()) cases += "        " + join(none, "|") + ") return 0 ;;\n";  // a number or a word
    out += "    " + s->get_name() + ")\n";
    if (!cases.empty()) out += "      case $prev in\n" + cases + "      esac\n";
    out += "      opts=" + sh_quote(join(opts, " ")) + "\n      ;;\n";
  }
  out +=
      "    *) return 0 ;;\n"
      "  esac\n"
      "  if [[ $cur == -* ]]; then\n"
      "    mapfile -t COMPREPLY < <(compgen -W \"$opts\" -- \"$cur\")\n"
      "  else\n"
      "    mapfile -t COMPREPLY < <(compgen -f -- \"$cur\")\n"
      "  fi\n"
      "  return 0\n"
      "}\n"
      "complete -o filenames -F _dcurves dcurves\n";
  return out;
}

// A description inside zsh's _arguments "[...]" (in single quotes).
std::string zsh_desc(const std::string& s) {
  std::string r;
  for (char c : s) {
    if (c == '[' || c == ']' || c == '\\') r += '\\';
    if (c == '\'') r += "'\\''";
    else r += c;
  }
  return r;
}

std::string zsh_option(const CLI::Option* o) {
  const std::vector<std::string> shorts = short_names(o), longs = long_names(o);
  std::vector<std::string> spelled;
  for (const std::string& n : shorts) spelled.push_back(n + (is_flag(o) ? "" : "+"));
  for (const std::string& n : longs) spelled.push_back(n + (is_flag(o) ? "" : "="));
  const std::vector<std::string> all = all_names(o);
  std::string spec;
  // Exclusive spellings; --help and --version end the command line.
  const bool ends = o->get_name() == "--help" || o->get_name() == "--version";
  const std::string excl = ends ? "(- *)" : all.size() > 1 ? "(" + join(all, " ") + ")" : "";
  if (spelled.size() > 1)
    spec = (excl.empty() ? "" : "'" + excl + "'") + "{" + join(spelled, ",") + "}'";
  else
    spec = "'" + excl + spelled[0];
  spec += "[" + zsh_desc(option_summary(o)) + "]";
  if (!is_flag(o)) {
    const std::string label = zsh_desc(type_parts(o).first.empty() ? "value" : type_parts(o).first);
    if (!choices(o).empty()) spec += ":" + label + ":(" + join(choices(o), " ") + ")";
    else if (takes_file(o)) spec += ":" + label + ":_files";
    else spec += ":" + label + ":";
  }
  return spec + "'";
}

std::string zsh_function(const std::string& fn, const CLI::App* a, bool files) {
  std::string out = fn + "() {\n  _arguments -s -S \\\n";
  for (const CLI::Option* o : options_of(a, false)) out += "    " + zsh_option(o) + " \\\n";
  out += files ? "    '*:file:_files'\n" : "    \n";
  return out + "}\n\n";
}

std::string zsh(const CLI::App& app, const Commands& commands) {
  std::string out = "#compdef dcurves\n" + generated("#");
  out += "# zsh completion for dcurves: commands, then each command's options and\n"
         "# their values; file names for the arguments.\n\n";
  for (const CLI::App* s : commands) {
    std::string fn = "_dcurves_" + s->get_name();
    std::replace(fn.begin(), fn.end(), '-', '_');
    out += zsh_function(fn, s, !options_of(s, true).empty());
  }
  out += "_dcurves() {\n  local curcontext=$curcontext state line\n  typeset -A opt_args\n"
         "  local -a commands\n  commands=(\n";
  for (const CLI::App* s : commands)
    out += "    " + sh_quote(s->get_name() + ":" + shorten(summary(s->get_description(), true), 80)) + "\n";
  out += "  )\n  _arguments -C \\\n";
  for (const CLI::Option* o : options_of(&app, false)) out += "    " + zsh_option(o) + " \\\n";
  out += "    '1: :->command' \\\n    '*:: :->args' && return\n"
         "  case $state in\n"
         "    command) _describe -t commands 'dcurves command' commands ;;\n"
         "    args)\n      curcontext=${curcontext%:*:*}:dcurves-$words[1]:\n"
         "      case $words[1] in\n";
  for (const CLI::App* s : commands) {
    std::string fn = "_dcurves_" + s->get_name();
    std::replace(fn.begin(), fn.end(), '-', '_');
    out += "        " + s->get_name() + ") " + fn + " ;;\n";
  }
  out += "      esac ;;\n  esac\n}\n\n"
         "if [[ $zsh_eval_context[-1] == loadautofunc ]]; then\n  _dcurves \"$@\"\nelse\n"
         "  compdef _dcurves dcurves\nfi\n";
  return out;
}

// Inside single quotes in fish: \ and ' escaped.
std::string fish_quote(const std::string& s) {
  std::string r = "'";
  for (char c : s) {
    if (c == '\\' || c == '\'') r += '\\';
    r += c;
  }
  return r + "'";
}

std::string fish_option(const std::string& condition, const CLI::Option* o) {
  std::string out = "complete -c dcurves -n " + fish_quote(condition);
  for (const std::string& s : o->get_snames()) out += " -s " + s;
  for (const std::string& l : o->get_lnames()) out += " -l " + l;
  if (!is_flag(o)) {
    if (!choices(o).empty()) out += " -x -a " + fish_quote(join(choices(o), " "));
    else if (takes_file(o)) out += " -r -F";
    else out += " -x";
  }
  return out + " -d " + fish_quote(option_summary(o)) + "\n";
}

std::string fish(const CLI::App& app, const Commands& commands) {
  std::string out = generated("#");
  out += "# fish completion for dcurves: commands, then each command's options and\n"
         "# their values; file names for the arguments.\n"
         "complete -c dcurves -f\n";
  for (const CLI::Option* o : options_of(&app, false)) out += fish_option("__fish_use_subcommand", o);
  for (const CLI::App* s : commands)
    out += "complete -c dcurves -n '__fish_use_subcommand' -a " + fish_quote(s->get_name()) + " -d " +
           fish_quote(shorten(summary(s->get_description(), true), 80)) + "\n";
  for (const CLI::App* s : commands) {
    const std::string cond = "__fish_seen_subcommand_from " + s->get_name();
    out += "\n";
    if (!options_of(s, true).empty()) out += "complete -c dcurves -n " + fish_quote(cond) + " -F\n";
    for (const CLI::Option* o : options_of(s, false)) out += fish_option(cond, o);
  }
  return out;
}

bool write(const fs::path& path, const std::string& text) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) {
    std::fprintf(stderr, "dcurves_docgen: cannot write %s\n", path.string().c_str());
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: dcurves_docgen OUTDIR\n");
    return 2;
  }
  return dcurves::cli::run_guarded([&]() -> int {
    // The same definitions as main.cpp and vision_main.cpp.
    CLI::App app{dcurves::cli::kDescription, "dcurves"};
    app.set_version_flag("-V,--version", std::string("dcurves " DCURVES_VERSION), dcurves::cli::kVersionHelp);
    int status = 0;
    dcurves::cli::add_core_commands(app, status);
#ifdef DCURVES_DOCGEN_VISION
    dcurves::cli::add_vectorize(app, status);
    dcurves::cli::add_sample_colors(app, status);
    dcurves::cli::add_abstract(app, status);
    dcurves::cli::add_simplify_video(app, status);
    dcurves::cli::add_watercolor(app, status);
#ifdef DCURVES_HAVE_scene
    dcurves::cli::add_stylize3d(app, status);
#endif
    dcurves::cli::add_intrinsic(app, status);
    dcurves::cli::add_relight(app, status);
#endif
    Commands commands;
    for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) commands.push_back(s);

    const fs::path out = argv[1];
    const fs::path man = out / "man" / "man1";
    // Pages of commands that are gone do not stay.
    std::error_code ec;
    if (fs::is_directory(man, ec))
      for (const auto& e : fs::directory_iterator(man, ec))
        if (e.path().extension() == ".1" && e.path().filename().string().starts_with("dcurves")) fs::remove(e.path(), ec);
    bool ok = write(man / "dcurves.1", top_page(app, commands));
    for (const CLI::App* s : commands) ok = write(man / (page_name(s) + ".1"), command_page(s, commands)) && ok;
    ok = write(out / "bash-completion" / "completions" / "dcurves", bash(app, commands)) && ok;
    ok = write(out / "zsh" / "site-functions" / "_dcurves", zsh(app, commands)) && ok;
    ok = write(out / "fish" / "vendor_completions.d" / "dcurves.fish", fish(app, commands)) && ok;
    return ok ? 0 : 1;
  });
}
