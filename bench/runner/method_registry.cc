#include "bench/runner/method_registry.h"

#include <set>

#include "bench/runner/ncsfm_methods.h"
#include "bench/runner/opengv_methods.h"

namespace ncsfm {
namespace bench {

std::vector<std::shared_ptr<const Method>> AllMethods() {
  std::vector<std::shared_ptr<const Method>> methods;
  AppendNcsfmMethods(&methods);
  AppendOpenGVMethods(&methods);
  return methods;
}

std::vector<std::string> AllMethodNames() {
  std::vector<std::string> names;
  for (const auto& m : AllMethods()) names.push_back(m->name());
  return names;
}

bool SelectMethods(const std::vector<std::string>& names, std::vector<std::shared_ptr<const Method>>* methods,
                   std::string* error) {
  const std::vector<std::shared_ptr<const Method>> all = AllMethods();
  methods->clear();
  std::set<std::string> seen;
  for (const std::string& name : names) {
    if (!seen.insert(name).second) {
      *error = "method '" + name + "' is listed twice";
      return false;
    }
    bool found = false;
    for (const auto& m : all) {
      if (m->name() == name) {
        methods->push_back(m);
        found = true;
        break;
      }
    }
    if (!found) {
      *error = "unknown method '" + name + "' (known:";
      for (const auto& m : all) *error += " " + m->name();
      *error += ")";
      return false;
    }
  }
  return true;
}

}  // namespace bench
}  // namespace ncsfm
