// Shared command-line handling for the stage executables (rs-*). A stage's main()
// declares its flags, then hands a body to RunStage, which handles --help, argument
// errors, and maps exceptions to exit codes:
//   0 success; 2 bad input or config (InputError, usage errors); 1 internal error.
// Every stage also takes --depfile FILE: after its outputs, FILE is written as a make rule
// "FILE: <every input read>" (plus an empty rule per input, so that a deleted input re-runs
// the stage), for stages whose inputs the Makefile cannot list (rs-parse of a single-file
// campaign reads the radio CSVs beside it).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pipeline/core/types.h"
#include "pipeline/io/config.h"
#include "pipeline/io/provenance.h"

namespace rs {

struct FlagSpec {
  std::string name;      // Without dashes, e.g. "odometry".
  std::string help;      // One line.
  bool required = true;  // Optional flags default to "".
  bool is_output = false;
  bool repeatable = false;  // May be given several times (Args::GetAll); else once at most.
  // "" = the value is a file path (an input of the stage unless is_output). Otherwise the
  // flag takes a value that is no file (e.g. a section or technology name): what --help shows
  // for it ("SECTION", "TECH"), and StageInputFiles leaves it out. Declare such flags with
  // ValueFlag (or TechnologyFlag).
  std::string value_name = "";
};

struct StageSpec {
  std::string tool;     // Executable name, e.g. "rs-train".
  std::string summary;  // Purpose, a few lines.
  std::string section;  // Config section read by --config ("" = stage takes no config).
  std::vector<FlagSpec> flags;
};

class Args {
 public:
  // Value of a flag ("" when an optional flag was not given).
  const std::string& Get(const std::string& name) const;
  bool Has(const std::string& name) const;
  // Every value given for a repeatable flag (flags given several times).
  std::vector<std::string> GetAll(const std::string& name) const;
  const std::string& config() const { return Get("config"); }

 private:
  friend int RunStage(const StageSpec&, int, char**, const std::function<void(const Args&)>&);
  std::multimap<std::string, std::string> values_;
};

int RunStage(const StageSpec& spec, int argc, char** argv,
             const std::function<void(const Args&)>& body);

// Loads the stage's options from --config (defaults when absent) and checks them.
template <class Options>
Options LoadStageOptions(const StageSpec& spec, const Args& args) {
  return LoadOptions<Options>(args.config(), spec.section);
}

// A path as provenance records it: relative to the directory named by the environment
// variable RS_PROVENANCE_ROOT (the Makefile sets it to OUT) when the path lies below it,
// otherwise as given. A campaign reprocessed into another OUT then gives identical bytes.
std::string ProvenancePath(const std::string& path);

// A flag whose value is no file (see FlagSpec::value_name), optional unless `required`.
FlagSpec ValueFlag(const std::string& name, const std::string& value_name, const std::string& help,
                   bool required = false);

// --technology: its flag and its value (InputError naming the flag unless wifi or lte).
FlagSpec TechnologyFlag(const std::string& help = "wifi or lte");
Technology GetTechnology(const Args& args);

// Every NAME=PATH given to the repeatable flag `flag` (its help starts "NAME=<form>", e.g.
// --compare radio=traj.json), as {NAME, PATH}; InputError naming the flag and the expected
// form when either part is empty.
std::vector<std::pair<std::string, std::string>> GetNamedPaths(const StageSpec& spec,
                                                               const Args& args,
                                                               const std::string& flag);

// The input files on the command line, for provenance and --depfile, in flag order: every
// value given to a flag that is neither an output nor declared a value (FlagSpec::value_name),
// with the PATH of NAME=PATH flags (help starting "NAME="). Files a stage finds itself (beside a
// campaign) are the stage's to add.
std::vector<std::string> StageInputFiles(const StageSpec& spec, const Args& args);

// Remembers the files a stage read, for --depfile (written by RunStage after the body).
void NoteStageInputs(const std::vector<std::string>& inputs);

// Provenance of an output: tool, config path, effective options and hashes of inputs
// (paths by ProvenancePath). The inputs are also what --depfile lists.
template <class Options>
Provenance StageProvenance(const StageSpec& spec, const Args& args, Options& options,
                           const std::vector<std::string>& inputs) {
  const std::string json = FieldsToJson([&](FieldVisitor& v) { options.Visit(v); });
  NoteStageInputs(inputs);
  Provenance p = MakeProvenance(spec.tool, ProvenancePath(args.config()), json, inputs);
  for (InputHash& in : p.inputs) in.path = ProvenancePath(in.path);
  return p;
}

}  // namespace rs
