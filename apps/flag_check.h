#ifndef NCSFM_APPS_FLAG_CHECK_H_
#define NCSFM_APPS_FLAG_CHECK_H_

// Command-line checking for the ncsfm tools: gflags' parser exits with status 1 on an unknown flag or
// an invalid value, while the tools promise exit status 2 for usage errors. CheckCommandLine checks
// every argument the way gflags would accept it (--name=value, --name value, -name, --bool, --nobool,
// "--" ending the flags) and sets each value, so that afterwards gflags::ParseCommandLineFlags cannot
// fail. Shared by ncsfm_calibrate and ncsfm_datagen (library target ncsfm_flag_check).

#include <string>

namespace ncsfm {
namespace internal {

// False with *error ("unknown flag --x", "invalid value 'abc' for --seed (uint64)", "flag --out needs
// a value", "unexpected argument 'x'") on the first bad argument. *help is set if --help, --helpshort
// or --helpfull is among them (their values are not checked).
bool CheckCommandLine(int argc, char** argv, bool* help, std::string* error);

}  // namespace internal
}  // namespace ncsfm

#endif  // NCSFM_APPS_FLAG_CHECK_H_
