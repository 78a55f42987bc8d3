// The list of built-in fill methods. Each method's file exposes one function returning its MethodInfo.
#include "gapfill/fill.h"
#include "methods.h"

namespace gapfill {

const std::vector<MethodInfo>& Methods() {
  static const std::vector<MethodInfo> methods = [] {
    std::vector<MethodInfo> m;
    m.push_back(Gomes2021Method());
    m.push_back(Gomes2021RigidMethod());
    m.push_back(LinearMethod());
    m.push_back(SplineMethod());
    m.push_back(PatternMethod());
    m.push_back(RigidMethod());
    m.push_back(PcaMethod());
    m.push_back(AutoMethod());
    return m;
  }();
  return methods;
}

const MethodInfo* FindMethod(std::string_view name) {
  for (const auto& m : Methods())
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace gapfill
