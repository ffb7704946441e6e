#include "dockbench/calib/view_set.h"

#include <optional>
#include <utility>

#include "dockbench/calib/detection_cache.h"
#include "dockbench/io/image_io.h"

namespace dockbench::calib {
namespace {

// The cache and the accumulating set of one run.
class ViewSetBuilder {
 public:
  ViewSetBuilder(const CalibrationTarget& target, const ViewSetOptions& options)
      : target_(target), options_(options) {}

  bool LoadCache() {
    if (options_.cache_path.empty()) return true;
    std::string error;
    auto loaded = DetectionCache::Load(options_.cache_path,
                                       DetectionSettingsKey(target_, options_.detection),
                                       &out_.cache_note, &error);
    if (!loaded) return Fail(ViewSetStatus::kCacheUnreadable, error);
    cache_ = std::move(*loaded);
    return true;
  }

  // One image or frame: from the cache when it has it, else detected (and
  // cached when readable; an unreadable one ends the run).
  template <typename Detect>
  bool Take(const std::string& name, const std::string& stamp, const Detect& detect) {
    std::optional<ViewDetection> d = cache_.Find(name, stamp, target_.NumPoints());
    if (d) {
      ++out_.cached;
    } else {
      d = detect();
      if (d->readable) cache_.Store(name, stamp, *d);
    }
    if (!d->readable)
      return Fail(ViewSetStatus::kUnreadableInput, name + ": " + d->message);
    if (out_.width_px == 0) {
      out_.width_px = d->width_px;
      out_.height_px = d->height_px;
    } else if (d->width_px != out_.width_px || d->height_px != out_.height_px) {
      return Fail(ViewSetStatus::kSizeMismatch,
                  d->image_path + ": image is " + std::to_string(d->width_px) + " x " +
                      std::to_string(d->height_px) + ", the others " +
                      std::to_string(out_.width_px) + " x " +
                      std::to_string(out_.height_px));
    }
    if (d->found) {
      out_.views.push_back(ViewFromDetection(*d, target_));
      out_.detection_of_view.push_back(static_cast<int>(out_.all.size()));
    }
    out_.all.push_back(std::move(*d));
    return true;
  }

  bool Fail(ViewSetStatus status, std::string message) {
    out_.status = status;
    out_.message = std::move(message);
    return false;
  }

  ViewSet Finish(const std::string& source) {
    if (!options_.cache_path.empty()) out_.cache_json = cache_.ToJson();
    if (out_.views.empty()) {
      Fail(ViewSetStatus::kTooFewViews,
           source + ": the target (" + std::string(TargetTypeName(target_.type)) + " " +
               std::to_string(target_.cols) + " x " + std::to_string(target_.rows) +
               ") was found in none of " + std::to_string(out_.all.size()) + " images");
    } else if (out_.views.size() < 3) {
      Fail(ViewSetStatus::kTooFewViews, source + ": the target was found in only " +
                                            std::to_string(out_.views.size()) + " of " +
                                            std::to_string(out_.all.size()) +
                                            " images; calibration needs at least 3");
    }
    return std::move(out_);
  }

  ViewSet Failed() { return std::move(out_); }
  std::size_t num_detections() const { return out_.all.size(); }
  std::size_t num_views() const { return out_.views.size(); }

 private:
  const CalibrationTarget& target_;
  const ViewSetOptions& options_;
  DetectionCache cache_;
  ViewSet out_;
};

// A chessboard counted by its squares instead of its inner corners (9 x 7
// for 8 x 6) is found in no view, after the whole folder. Once the first
// kFirstViews views find nothing, the neighbouring counts are tried on
// them; one found in most of them is the answer to give, at once.
constexpr int kFirstViews = 3;

std::string MiscountedBoard(const std::vector<std::string>& images,
                            const CalibrationTarget& target,
                            const DetectionOptions& detection) {
  if (target.type != TargetType::kChessboard) return "";
  for (int d : {-1, +1}) {
    CalibrationTarget other = target;
    other.cols += d;
    other.rows += d;
    if (other.cols < 2 || other.rows < 2) continue;
    int found = 0;
    for (int i = 0; i < kFirstViews; ++i)
      found += DetectTarget(images[i], other, detection).found;
    if (2 * found > kFirstViews)
      return "the chessboard " + std::to_string(target.cols) + " x " +
             std::to_string(target.rows) + " was found in none of the first " +
             std::to_string(kFirstViews) + " images, but is found as " +
             std::to_string(other.cols) + " x " + std::to_string(other.rows) +
             " inner corners in " + std::to_string(found) + " of them" +
             (d < 0 ? ": did you count squares? inner_corners counts the corners "
                      "where four squares meet, one fewer than the squares a side"
                    : ": inner_corners counts the corners where four squares meet");
  }
  return "";
}

}  // namespace

ViewSet DetectViewsInImages(const std::string& folder_or_glob,
                            const CalibrationTarget& target,
                            const ViewSetOptions& options) {
  ViewSetBuilder builder(target, options);
  if (!builder.LoadCache()) return builder.Failed();
  const std::vector<std::string> images = io::ListImages(folder_or_glob);
  if (images.empty()) {
    builder.Fail(ViewSetStatus::kNoImages,
                 folder_or_glob + ": no images (png, jpg, bmp, tif, pgm, ppm) found");
    return builder.Failed();
  }
  const int total = static_cast<int>(images.size());
  for (int i = 0; i < total; ++i) {
    if (options.progress) options.progress(i, total, images[i]);
    if (!builder.Take(images[i], FileStamp(images[i]),
                      [&] { return DetectTarget(images[i], target, options.detection); }))
      return builder.Failed();
    if (i + 1 == kFirstViews && builder.num_views() == 0 && total > kFirstViews) {
      const std::string why = MiscountedBoard(images, target, options.detection);
      if (!why.empty()) {
        builder.Fail(ViewSetStatus::kTooFewViews, folder_or_glob + ": " + why);
        return builder.Failed();
      }
    }
  }
  return builder.Finish(folder_or_glob);
}

ViewSet DetectViewsInFrames(const io::FrameReader& next, int total_frames,
                            const std::string& source, const std::string& stamp,
                            const CalibrationTarget& target,
                            const ViewSetOptions& options) {
  ViewSetBuilder builder(target, options);
  if (!builder.LoadCache()) return builder.Failed();
  std::string name, error;
  cv::Mat frame;
  for (int i = 0; next(&name, &frame, &error); ++i) {
    if (options.progress) options.progress(i, total_frames, name);
    if (!builder.Take(name, stamp, [&] {
          return DetectTargetInImage(frame, name, target, options.detection);
        }))
      return builder.Failed();
  }
  if (builder.num_detections() == 0) {
    builder.Fail(ViewSetStatus::kUnreadableInput, source + ": no frame could be decoded");
    return builder.Failed();
  }
  return builder.Finish(source);
}

}  // namespace dockbench::calib
