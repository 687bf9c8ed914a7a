#ifndef NCSFM_BENCH_RUNNER_METHOD_REGISTRY_H_
#define NCSFM_BENCH_RUNNER_METHOD_REGISTRY_H_

#include <memory>
#include <string>
#include <vector>

#include "bench/runner/method.h"

namespace ncsfm {
namespace bench {

// Every method the runner knows, in a fixed order (the order of tables and legends). Each method family lives
// in its own file and appends its methods in one call from AllMethods() (method_registry.cc); adding a method
// means adding its file, its line in method_registry.cc and its source in bench/runner/CMakeLists.txt.
std::vector<std::shared_ptr<const Method>> AllMethods();

// Names of AllMethods(), in order.
std::vector<std::string> AllMethodNames();

// The methods named in `names` (in the order given). Returns false and sets *error for an unknown or
// repeated name.
bool SelectMethods(const std::vector<std::string>& names, std::vector<std::shared_ptr<const Method>>* methods,
                   std::string* error);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_METHOD_REGISTRY_H_
