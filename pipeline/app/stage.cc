#include "pipeline/app/stage.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "pipeline/core/error.h"
#include "pipeline/io/atomic_file.h"

namespace rs {

namespace {

std::vector<std::string>& StageInputs() {
  static std::vector<std::string> inputs;
  return inputs;
}

// A path in make syntax: spaces and "#" escaped, "$" doubled.
std::string MakeQuote(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == ' ' || c == '#') out += '\\';
    out += c == '$' ? std::string("$$") : std::string(1, c);
  }
  return out;
}

void WriteDepfile(const std::string& path) {
  std::string rule = MakeQuote(path) + ":";
  std::string empty_rules;
  for (const std::string& in : StageInputs()) {
    rule += " " + MakeQuote(in);
    empty_rules += MakeQuote(in) + ":\n";
  }
  WriteTextAtomically(path, "# The files the stage read (written after its outputs).\n" + rule +
                                "\n" + empty_rules);
}

}  // namespace

std::string ProvenancePath(const std::string& path) {
  const char* root = std::getenv("RS_PROVENANCE_ROOT");
  if (root == nullptr || *root == '\0' || path.empty()) return path;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path abs_root = fs::absolute(root, ec).lexically_normal();
  const fs::path abs_path = fs::absolute(path, ec).lexically_normal();
  if (ec) return path;
  const fs::path rel = abs_path.lexically_relative(abs_root);
  if (rel.empty() || *rel.begin() == "..") return path;
  return rel.generic_string();
}

void NoteStageInputs(const std::vector<std::string>& inputs) {
  for (const std::string& in : inputs) {
    bool seen = false;
    for (const std::string& s : StageInputs()) seen = seen || s == in;
    if (!seen) StageInputs().push_back(in);
  }
}

const std::string& Args::Get(const std::string& name) const {
  static const std::string kEmpty;
  auto it = values_.find(name);
  return it == values_.end() ? kEmpty : it->second;
}

bool Args::Has(const std::string& name) const { return values_.count(name) > 0; }

std::vector<std::string> Args::GetAll(const std::string& name) const {
  std::vector<std::string> out;
  auto range = values_.equal_range(name);
  for (auto it = range.first; it != range.second; ++it) out.push_back(it->second);
  return out;
}

FlagSpec ValueFlag(const std::string& name, const std::string& value_name, const std::string& help,
                   bool required) {
  return {name, help, required, false, false, value_name};
}

FlagSpec TechnologyFlag(const std::string& help) {
  return ValueFlag("technology", "TECH", help, true);
}

Technology GetTechnology(const Args& args) {
  return TechnologyOrThrow(args.Get("technology"), "--technology", 0, "");
}

namespace {

bool IsNamedPathFlag(const FlagSpec& f) { return f.help.rfind("NAME=", 0) == 0; }

// NAME=PATH of flag f (the expected form is the first word of its help).
std::pair<std::string, std::string> SplitNamedPath(const FlagSpec& f, const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw InputError("--" + f.name, 0,
                     "'" + text + "': expected " + f.help.substr(0, f.help.find_first_of(" ,")));
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace

std::vector<std::pair<std::string, std::string>> GetNamedPaths(const StageSpec& spec,
                                                               const Args& args,
                                                               const std::string& flag) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const FlagSpec& f : spec.flags) {
    if (f.name != flag) continue;
    for (const std::string& value : args.GetAll(f.name)) out.push_back(SplitNamedPath(f, value));
  }
  return out;
}

std::vector<std::string> StageInputFiles(const StageSpec& spec, const Args& args) {
  std::vector<std::string> files;
  for (const FlagSpec& f : spec.flags) {
    if (f.is_output || !f.value_name.empty()) continue;
    for (const std::string& value : args.GetAll(f.name)) {
      if (value.empty()) continue;
      files.push_back(IsNamedPathFlag(f) ? SplitNamedPath(f, value).second : value);
    }
  }
  return files;
}

namespace {

// What a flag's value is, for --help: a path unless the flag declares a value name or takes
// NAME=PATH pairs.
std::string ValueName(const FlagSpec& f) {
  if (f.name == "help") return "";
  if (!f.value_name.empty()) return f.value_name;
  if (IsNamedPathFlag(f)) return "NAME=PATH";
  return "PATH";
}

void PrintHelp(const StageSpec& spec, std::vector<FlagSpec> flags) {
  std::cout << "Usage: " << spec.tool << " [flags]\n\n" << spec.summary << "\n\nFlags:\n";
  for (const FlagSpec& f : flags) {
    std::string left = "  --" + f.name + " " + ValueName(f);
    if (left.size() < 26) left.resize(26, ' ');
    std::cout << left << f.help << (f.required ? "" : " (optional)")
              << (f.is_output ? " [output]" : "") << "\n";
  }
  std::cout << "\nExit codes: 0 success, 2 bad input or config, 1 internal error.\n";
}

}  // namespace

namespace {

// Appends "tool<TAB>seconds<TAB>first output" to $RS_TIMINGS_FILE when it is set (the
// Makefile sets it to $(OUT)/timings.tsv for the report). Outputs themselves carry no time.
void RecordTiming(const StageSpec& spec, const Args& args, std::chrono::duration<double> elapsed) {
  const char* file = std::getenv("RS_TIMINGS_FILE");
  if (file == nullptr || *file == '\0') return;
  std::string out;
  for (const FlagSpec& f : spec.flags) {
    if (f.is_output && args.Has(f.name) && out.empty()) out = args.Get(f.name);
  }
  std::ofstream(file, std::ios::app) << spec.tool << '\t' << elapsed.count() << '\t' << out << '\n';
}

}  // namespace

int RunStage(const StageSpec& spec, int argc, char** argv,
             const std::function<void(const Args&)>& body) {
  std::vector<FlagSpec> flags = spec.flags;
  if (!spec.section.empty()) {
    flags.push_back({"config",
                     "YAML config; reads section '" + spec.section +
                         "' (see configs/default.yaml); defaults when absent",
                     false, false});
  }
  flags.push_back(
      {"depfile", "make rule listing the files read, written after the outputs", false, true});
  flags.push_back({"help", "print this help", false, false});
  Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      PrintHelp(spec, flags);
      return 0;
    }
    std::string name, value;
    bool have_value = false;
    if (arg.rfind("--", 0) == 0) {
      name = arg.substr(2);
      const size_t eq = name.find('=');
      if (eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        have_value = true;
      }
    }
    const FlagSpec* spec_flag = nullptr;
    for (const FlagSpec& f : flags) {
      if (f.name == name) spec_flag = &f;
    }
    if (name.empty() || spec_flag == nullptr) {
      std::cerr << spec.tool << ": error: unknown argument '" << arg << "' (see --help)\n";
      return 2;
    }
    if (!have_value) {
      if (i + 1 >= argc) {
        std::cerr << spec.tool << ": error: --" << name << " needs a value\n";
        return 2;
      }
      value = argv[++i];
    }
    if (FindInvalidUtf8(value) != std::string::npos) {
      std::cerr << spec.tool << ": error: --" << name << ": the value is not UTF-8 text\n";
      return 2;
    }
    if (!spec_flag->repeatable && args.Has(name)) {
      std::cerr << spec.tool << ": error: --" << name << " given twice (it takes one value)\n";
      return 2;
    }
    args.values_.emplace(name, value);
  }
  for (const FlagSpec& f : flags) {
    if (f.required && !args.Has(f.name)) {
      std::cerr << spec.tool << ": error: missing required flag --" << f.name << " (see --help)\n";
      return 2;
    }
  }
  try {
    const auto start = std::chrono::steady_clock::now();
    // All outputs or none: a stage failing on a later file leaves the earlier ones untouched.
    OutputTransaction outputs;
    body(args);
    outputs.Commit();
    RecordTiming(spec, args, std::chrono::steady_clock::now() - start);
    // The stamp last, once every output is in place.
    if (args.Has("depfile")) WriteDepfile(args.Get("depfile"));
  } catch (const InputError& e) {
    std::cerr << spec.tool << ": error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << spec.tool << ": internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace rs
