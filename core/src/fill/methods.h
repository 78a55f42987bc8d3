// Internal: one factory per built-in method, listed in registry.cc.
#pragma once

#include "gapfill/fill.h"

namespace gapfill {

MethodInfo Gomes2021Method();  // gomes2021.cc
MethodInfo Gomes2021RigidMethod();  // gomes2021_rigid.cc
MethodInfo LinearMethod();     // linear.cc
MethodInfo SplineMethod();     // spline.cc
MethodInfo PatternMethod();    // pattern.cc
MethodInfo RigidMethod();      // rigid.cc
MethodInfo PcaMethod();        // pca.cc
MethodInfo AutoMethod();       // auto.cc

}  // namespace gapfill
