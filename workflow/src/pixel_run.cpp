#include "dockbench/workflow/pixel_run.h"

#include "dockbench/io/json_text.h"

namespace dockbench::workflow {

std::optional<PixelPoser> PixelPoser::Create(const CameraModel& camera,
                                             const Layout& layout,
                                             const PoseOptions& options,
                                             std::string source, std::string layout_name,
                                             bool by_keyword, std::string* error) {
  PixelPoseOptions pixel_options = PixelPoseOptionsOf(options);
  if (!CheckPixelPoseOptions(pixel_options, error)) return std::nullopt;
  std::optional<PoseFilter> filter;
  if (options.filter) {
    filter = PoseFilter::Create(camera, layout, options, 1, error, 0.0,
                                /*frames_have_times=*/true, by_keyword);
    if (!filter) return std::nullopt;
  }
  return PixelPoser(camera, layout, std::move(pixel_options), std::move(filter),
                    std::move(source), std::move(layout_name));
}

std::optional<PixelFrameResult> PixelPoser::Process(const io::FrameObservation& frame,
                                                    std::string* error) {
  std::optional<io::PoseRecord> record =
      PosePixelFrame(*camera_, *layout_, frame, options_, source_, layout_name_, error);
  if (!record) return std::nullopt;
  PixelFrameResult result{std::move(*record), std::nullopt};
  if (filter_) {
    result.filtered = filter_->Step(frame, result.record, error);
    if (!result.filtered) {
      *error = source_ + ": " + *error;
      return std::nullopt;
    }
  }
  return result;
}

std::optional<PixelStreamRun> PosePixelStream(PixelPoser& poser,
                                              const ObservationReader& next,
                                              const PixelStreamSettings& settings,
                                              const TextSink& text, std::string* error) {
  const bool csv = settings.format == PoseOutputFormat::kCsv;
  const bool filtered = poser.filter() != nullptr;
  if (csv) {
    // The pose's columns, then the filter's on the same row.
    text(io::PoseCsvColumns() + (filtered ? FilterCsvHeader() : std::string()) + "\n");
  }
  error->clear();
  PixelStreamRun run;
  io::FrameObservation frame;
  while (next(&frame, error)) {
    const std::optional<PixelFrameResult> result = poser.Process(frame, error);
    if (!result) return std::nullopt;
    ++run.frames;
    if (csv) {
      text(io::PoseCsvRow(result->record) +
           (result->filtered ? FilterCsvColumns(*result->filtered) : "") + "\n");
    } else {
      nlohmann::json j = io::PoseRecordJson(result->record, settings.all_candidates);
      if (result->filtered) j["filter"] = FilterJson(*result->filtered);
      bool replaced = false;
      text(io::JsonText(j, -1, &replaced) + "\n");
      run.replaced_invalid_utf8 |= replaced;
    }
  }
  if (!error->empty()) return std::nullopt;
  return run;
}

}  // namespace dockbench::workflow
