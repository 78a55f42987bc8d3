#include "gapfill/session.h"

#include <algorithm>
#include <utility>

#include "gapfill/error.h"
#include "gapfill/formats.h"

namespace gapfill {

Session::Session() = default;
Session::~Session() = default;

void Session::CheckLoaded() const {
  if (!loaded_) throw Error(ErrorKind::kInvalidInput, "no trial is loaded (send a file first)");
}

const Trial& Session::loaded() const {
  CheckLoaded();
  return *loaded_;
}
const Trial& Session::base() const {
  CheckLoaded();
  return *base_;
}
const Trial& Session::current() const {
  CheckLoaded();
  return *current_;
}
const Body& Session::body() const {
  CheckLoaded();
  return body_;
}

void Session::SetBase(SharedTrial base) {
  split_.reset();
  split_trial_.reset();
  base_ = std::move(base);
  current_ = base_;
}

void Session::Load(ByteSpan bytes, std::string name) {
  auto trial = std::make_shared<const Trial>(ReadTrial(bytes));  // throws before anything changes
  Body body = FindBody(*trial);
  loaded_ = std::move(trial);
  body_ = std::move(body);
  SetBase(loaded_);
  name_ = std::move(name);
  mask_.reset();
}

const KnockoutMask& Session::Knockout(const KnockoutSpec& spec) {
  CheckLoaded();
  Trial t = *loaded_;
  KnockoutMask mask = gapfill::Knockout(t, spec);
  SetBase(std::make_shared<const Trial>(std::move(t)));
  mask_ = std::move(mask);
  return *mask_;
}

void Session::Undo() {
  CheckLoaded();
  SetBase(loaded_);
  mask_.reset();
}

FillReport Session::Keep(FillResult result) {
  if (!result.report.cancelled) current_ = std::make_shared<const Trial>(std::move(result.trial));
  return std::move(result.report);
}

FillReport Session::Fill(const FillOptions& options, bool from_current, const ProgressFn& progress) {
  CheckLoaded();
  return Keep(gapfill::Fill(from_current ? *current_ : *base_, options, progress));
}

Session::Written Session::Write(std::string_view export_format) const {
  FindExportFormat(export_format);  // a wrong name is said before "no trial is loaded": it needs no trial
  CheckLoaded();
  Written w;
  w.format = ExportFileFormat(export_format, *current_);
  w.bytes = WriteTrial(*current_, w.format);
  w.filled_samples = static_cast<std::size_t>(
      std::count(current_->state.begin(), current_->state.end(), SampleState::kFilled));
  w.suggested_name = SuggestedFileName(name_, w.format, w.filled_samples);
  return w;
}

Metrics Session::Measure() const {
  CheckLoaded();
  if (!mask_) throw Error(ErrorKind::kInvalidOptions, "no knock-out to evaluate (call knockout first)");
  return gapfill::Evaluate(*loaded_, *current_, *mask_);
}

Explanation Session::Explain(std::size_t marker, std::size_t frame, const FillOptions& options) const {
  CheckLoaded();
  const Trial& t = *base_;
  std::optional<Point3> truth;
  if (mask_ && marker < t.markers() && frame < t.frames && mask_->removed[t.sample(frame, marker)]) {
    const double* p = loaded_->at(frame, marker);
    truth = Point3{p[0], p[1], p[2]};
  }
  return gapfill::Explain(t, marker, frame, options, nullptr, truth);
}

ProtocolResult Session::Evaluate(const ProtocolOptions& options, Progress& progress) const {
  CheckLoaded();
  return RunProtocol(*loaded_, name_, options, progress);
}

const SplitFill& Session::PreparedSplit(const FillOptions& options) {
  CheckLoaded();
  if (!split_ || split_trial_ != base_ || !split_->PreparedFor(*base_, options, nullptr)) {
    split_.reset();
    split_trial_.reset();
    auto split = std::make_unique<SplitFill>(*base_, options);  // throws before anything changes
    split_trial_ = base_;
    split_ = std::move(split);
  }
  return *split_;
}

FillReport Session::Fuse(const FillOptions& options, const std::vector<const PassEstimates*>& passes,
                         const ProgressFn& progress) {
  CheckLoaded();
  return Keep(FuseFillPasses(*base_, options, passes, progress));
}

FillReport Session::Fuse(const FillOptions& options, const PassEstimates* forward, const PassEstimates* backward,
                         const ProgressFn& progress) {
  CheckLoaded();
  return Keep(FuseFillPasses(*base_, options, forward, backward, progress));
}

}  // namespace gapfill
