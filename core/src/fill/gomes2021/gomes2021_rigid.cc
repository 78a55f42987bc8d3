// gomes2021_rigid: gomes2021 with a fourth principle in every frame problem, the position its auxiliary markers'
// rigid motion (Kabsch) from the marker's last measured frame predicts (frame_problem.h RigidTerm, passes.cc
// RigidPrediction). Everything else is gomes2021's: auxiliary markers, UKF, passes, fusion. docs/algorithm.md,
// "gomes2021_rigid", lists every choice.
#include "gomes2021.h"
#include "fill/methods.h"

namespace gapfill {
MethodInfo Gomes2021RigidMethod() {
  return {"gomes2021_rigid",
          "gomes2021 plus a fourth principle: the position the auxiliary markers' rigid motion (Kabsch) from the "
          "marker's last measured frame predicts (fills start and end gaps)",
          gomes::FillByPasses, true};
}

}  // namespace gapfill
