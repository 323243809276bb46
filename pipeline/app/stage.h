// Shared command-line handling for the stage executables (rs-*). A stage's main()
// declares its flags, then hands a body to RunStage, which handles --help, argument
// errors, and maps exceptions to exit codes:
//   0 success; 2 bad input or config (InputError, usage errors); 1 internal error.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pipeline/io/config.h"
#include "pipeline/io/provenance.h"

namespace rs {

struct FlagSpec {
  std::string name;      // Without dashes, e.g. "odometry".
  std::string help;      // One line.
  bool required = true;  // Optional flags default to "".
  bool is_output = false;
  bool repeatable = false;  // May be given several times (Args::GetAll); else once at most.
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

// Provenance of an output: tool, config path, effective options and hashes of inputs.
template <class Options>
Provenance StageProvenance(const StageSpec& spec, const Args& args, Options& options,
                           const std::vector<std::string>& inputs) {
  const std::string json = FieldsToJson([&](FieldVisitor& v) { options.Visit(v); });
  return MakeProvenance(spec.tool, args.config(), json, inputs);
}

}  // namespace rs
