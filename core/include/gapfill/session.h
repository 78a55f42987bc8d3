// What a user has open: one trial as loaded, what a fill starts from, the latest result, a knockout, and the
// split fill last prepared. The WASM worker holds one Session per module instance and each of its requests is one
// call here; the tests drive the same object natively.
//
//   Session s;
//   s.Load(bytes, "walk.c3d");                  // loaded = base = current
//   s.body().bones;                              // the links the page draws, from the trial as loaded
//   s.Knockout({60, 2});                         // base = current = loaded with samples removed (§4.2)
//   FillReport r = s.Fill(options);              // current = the fill of base
//   Metrics m = s.Measure();                     // current against loaded over the removed samples (§4.5)
//   Session::Written w = s.Write("csv");         // bytes, the format written, "walk-filled.csv"
//   s.Undo();                                    // loaded = base = current again
//
// Memory: the three trials share one immutable copy until one of them changes, so a 216,000 × 100 trial (0.9 GB
// with its source file) leaves room for a fill in the 4 GB of a WASM module.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gapfill/bones.h"
#include "gapfill/evaluation.h"
#include "gapfill/explain.h"
#include "gapfill/fill.h"
#include "gapfill/knockout.h"
#include "gapfill/metrics.h"
#include "gapfill/split_fill.h"
#include "gapfill/trial.h"

namespace gapfill {

class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // Reads a file (any format of formats.h) and makes it the loaded, base and current trial; `name` is the file's
  // name, for Summary and Write. Drops the knockout and the prepared split fill. Throws Error(kInvalidInput) as
  // ReadTrial does; then the previous trial stays loaded, untouched.
  void Load(ByteSpan bytes, std::string name);

  // Every call below except has_trial throws (after the checks of its arguments that need no trial) Error(kInvalidInput, "no trial is loaded (send a file first)")
  // before anything was loaded.
  bool has_trial() const { return loaded_ != nullptr; }
  const Trial& loaded() const;   // as read
  const Trial& base() const;     // what Fill starts from: loaded, or loaded with the knockout's samples removed
  const Trial& current() const;  // the latest result: what Write writes
  const std::string& name() const { return name_; }
  const Body& body() const;      // FindBody of the trial as loaded (bones.h): kept through knockouts and fills
  const KnockoutMask* mask() const { return mask_ ? &*mask_ : nullptr; }  // null unless after Knockout

  // Removes samples from the loaded trial as Knockout() (knockout.h) does; base and current become the result.
  // Throws Error(kInvalidOptions) as Knockout() does, and then nothing changes.
  const KnockoutMask& Knockout(const KnockoutSpec& spec);

  // Back to the trial as loaded: drops fills, the knockout and the prepared split fill.
  void Undo();

  // Fills base (from_current: the latest result, e.g. what another method left missing) and makes the result
  // current. A cancelled fill leaves current as it was. Throws Error as Fill() does, and then nothing changes.
  FillReport Fill(const FillOptions& options, bool from_current = false, const ProgressFn& progress = {});

  struct Written {
    std::vector<std::uint8_t> bytes;
    FileFormat format = FileFormat::kC3d;  // what was written (a Nexus CSV asked for as "csv" stays Nexus)
    std::string suggested_name;            // SuggestedFileName(name, format, filled samples)
    std::size_t filled_samples = 0;        // of current
  };
  // Writes current as an ExportFormats() name ("c3d", "csv", "tsv", "trc"). Throws Error(kInvalidOptions) for
  // another name, and Error as WriteTrial does when the trial cannot be represented.
  Written Write(std::string_view export_format) const;

  // Current against the loaded trial over the knocked-out samples (metrics.h). Throws Error(kInvalidOptions)
  // when there is no knockout.
  Metrics Measure() const;

  // Explains the gomes2021 fill of base at one missing sample (explain.h); after a knockout, a removed sample's
  // truth is the loaded trial's.
  Explanation Explain(std::size_t marker, std::size_t frame, const FillOptions& options) const;

  // The paper's §4 experiment (evaluation.h) on the trial as loaded, under its name (which seeds the knockouts:
  // `gapfill bench` on the file of that name gives the same runs). The held trials are unchanged.
  ProtocolResult Evaluate(const ProtocolOptions& options, Progress& progress) const;

  // The split fill of base with these options (split_fill.h): the one prepared last when it was prepared for
  // base and these options, else a new one, which replaces it. Valid until the next call that changes base.
  const SplitFill& PreparedSplit(const FillOptions& options);

  // Fuses passes into the fill of base (FuseFillPasses) and makes the result current, as Fill does. The second
  // form takes one whole pass per direction (either null when not needed).
  FillReport Fuse(const FillOptions& options, const std::vector<const PassEstimates*>& passes,
                  const ProgressFn& progress = {});
  FillReport Fuse(const FillOptions& options, const PassEstimates* forward, const PassEstimates* backward,
                  const ProgressFn& progress = {});

 private:
  using SharedTrial = std::shared_ptr<const Trial>;
  void CheckLoaded() const;
  void SetBase(SharedTrial base);  // base = current = `base`, the split fill dropped
  FillReport Keep(FillResult result);

  SharedTrial loaded_, base_, current_;
  std::string name_;
  Body body_;
  std::optional<KnockoutMask> mask_;
  // The split fill last prepared and the trial it was prepared on (held, so that it stays valid while base
  // changes hands).
  SharedTrial split_trial_;
  std::unique_ptr<SplitFill> split_;
};

}  // namespace gapfill
