#include "dockbench/io/frame_reader.h"

#include <algorithm>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/imgcodecs.hpp>  // IMREAD_* only: decoding is the codecs plugin's
#include <stdexcept>
#include <thread>

#include "dockbench/io/image_io.h"

namespace dockbench::io {

FrameReader ImageFileReader(std::vector<std::string> paths) {
  auto files = std::make_shared<std::vector<std::string>>(std::move(paths));
  auto next = std::make_shared<std::size_t>(0);
  return [files, next](std::string* name, cv::Mat* image, std::string* error) {
    error->clear();
    if (*next >= files->size()) return false;
    const std::string& path = (*files)[(*next)++];
    *name = std::filesystem::path(path).filename().string();
    *image = ReadImageFile(path, cv::IMREAD_UNCHANGED, error);
    return true;
  };
}

namespace {

struct Frame {
  std::string name, error;
  cv::Mat image;
};

// Workers that take the next frame's name in turn (under source_mutex_, so
// that `next` runs on one thread at a time and the frames keep its order),
// decode it outside any lock, and file it under its number; the caller
// takes the numbers in order.
class DecodeAheadState {
 public:
  DecodeAheadState(PendingFrames next, int workers, int depth)
      : next_(std::move(next)), max_workers_(workers), depth_(depth) {}
  ~DecodeAheadState() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  bool Next(std::string* name, cv::Mat* image, std::string* error) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (threads_.empty()) threads_.emplace_back([this] { Work(false); });
    auto ready = [this] { return done_.count(handed_) || handed_ >= end_; };
    // Waiting for frames already being decoded, frame after frame: decoding
    // is slower than the caller, so another core decodes too. Where it is
    // faster (a JPEG beside its pose) one thread does, and the cores left
    // are the caller's.
    waits_ = ready() ? 0 : waits_ + (taken_ > handed_);
    if (waits_ >= 3 && static_cast<int>(threads_.size()) < max_workers_) {
      threads_.emplace_back([this] { Work(true); });
      waits_ = 0;
    }
    changed_.wait(lock, ready);
    const auto it = done_.find(handed_);
    if (it == done_.end()) return false;  // the end stays the end
    *name = std::move(it->second.name);
    *image = std::move(it->second.image);
    *error = std::move(it->second.error);
    done_.erase(it);
    ++handed_;
    changed_.notify_all();  // room for the next
    return true;
  }

 private:
  // A helper decodes only while the caller has no frame ready: where the
  // caller is the slower (a BMP's pose beside its decode) the first thread
  // keeps up alone and the helper leaves the cores to the caller.
  void Work(bool helper) {
    while (true) {
      if (helper) {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(
            lock, [this] { return stop_ || taken_ >= end_ || !done_.count(handed_); });
        if (stop_ || taken_ >= end_) return;
      }
      std::unique_lock<std::mutex> source(source_mutex_);
      std::int64_t number = 0;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        // Each thread that joined adds a frame in flight.
        const auto ahead = depth_ + static_cast<std::int64_t>(threads_.size()) - 1;
        changed_.wait(
            lock, [&] { return stop_ || taken_ >= end_ || taken_ < handed_ + ahead; });
        if (stop_ || taken_ >= end_) return;
        number = taken_;
      }
      PendingFrame pending;
      Frame f;
      bool more = false, last = false;
      try {
        more = next_(&pending);
      } catch (const std::exception& e) {
        // Not this thread's to end the process: the frame says it, the
        // stream ends after it.
        f.error = std::string("read failed: ") + e.what();
        more = last = true;
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        taken_ = number + 1;
        if (!more || last) end_ = more ? number + 1 : number;
      }
      changed_.notify_all();
      source.unlock();
      if (!more) return;
      if (!last) {
        f.name = std::move(pending.name);
        try {
          if (pending.decode) f.image = pending.decode(&f.error);
        } catch (const std::exception& e) {
          f.error = f.name + ": decode failed: " + e.what();
        }
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        done_[number] = std::move(f);
      }
      changed_.notify_all();
      if (last) return;
    }
  }

  PendingFrames next_;
  const int max_workers_;
  const std::int64_t depth_;
  int waits_ = 0;            // consecutive frames the caller waited for
  std::mutex source_mutex_;  // held while `next` runs
  std::mutex mutex_;         // the counters and done_
  std::condition_variable changed_;
  std::int64_t taken_ = 0, handed_ = 0;
  std::int64_t end_ = std::numeric_limits<std::int64_t>::max();  // frames there are
  std::map<std::int64_t, Frame> done_;
  bool stop_ = false;
  std::vector<std::thread>
      threads_;  // started by the first Next: a reader never read costs nothing
};

}  // namespace

FrameReader DecodeAhead(PendingFrames next, int workers, int depth) {
  auto state = std::make_shared<DecodeAheadState>(std::move(next), std::max(workers, 1),
                                                  std::max(depth, 1));
  return [state](std::string* name, cv::Mat* image, std::string* error) {
    return state->Next(name, image, error);
  };
}

PendingFrame DecodedFrame(std::string name, cv::Mat image, std::string error) {
  auto decoded = std::make_shared<Frame>(Frame{"", std::move(error), std::move(image)});
  PendingFrame frame;
  frame.name = std::move(name);
  frame.decode = [decoded](std::string* why) {
    *why = std::move(decoded->error);
    return std::move(decoded->image);
  };
  return frame;
}

FrameReader ReadAhead(FrameReader next, int depth) {
  // One worker, the frame decoded by `next` itself.
  auto source = std::make_shared<FrameReader>(std::move(next));
  return DecodeAhead(
      [source](PendingFrame* frame) {
        Frame f;
        if (!(*source)(&f.name, &f.image, &f.error)) return false;
        *frame = DecodedFrame(std::move(f.name), std::move(f.image), std::move(f.error));
        return true;
      },
      1, depth);
}

}  // namespace dockbench::io
