#include "apps/flag_check.h"

#include <gflags/gflags.h>

namespace ncsfm {
namespace internal {

bool CheckCommandLine(int argc, char** argv, bool* help, std::string* error) {
  *help = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") {
      if (i + 1 < argc) {
        *error = std::string("unexpected argument '") + argv[i + 1] + "'";
        return false;
      }
      break;
    }
    if (arg.size() < 2 || arg[0] != '-') {
      *error = "unexpected argument '" + arg + "' (flags are written --name=value)";
      return false;
    }
    const std::string body = arg.substr(arg[1] == '-' ? 2 : 1);
    const std::string::size_type eq = body.find('=');
    const std::string name = body.substr(0, eq);
    const bool has_value = eq != std::string::npos;
    std::string value = has_value ? body.substr(eq + 1) : std::string();
    if (name == "help" || name == "helpshort" || name == "helpfull") {
      *help = true;
      continue;
    }
    gflags::CommandLineFlagInfo info;
    if (!gflags::GetCommandLineFlagInfo(name.c_str(), &info)) {
      if (!has_value && name.compare(0, 2, "no") == 0 &&
          gflags::GetCommandLineFlagInfo(name.substr(2).c_str(), &info) && info.type == "bool") {
        continue;
      }
      *error = "unknown flag --" + name;
      return false;
    }
    if (info.type == "bool" && !has_value) continue;
    if (!has_value) {
      if (i + 1 >= argc) {
        *error = "flag --" + name + " needs a value";
        return false;
      }
      value = argv[++i];
    }
    if (gflags::SetCommandLineOption(name.c_str(), value.c_str()).empty()) {
      *error = "invalid value '" + value + "' for --" + name + " (" + info.type + ")";
      return false;
    }
  }
  return true;
}

}  // namespace internal
}  // namespace ncsfm
