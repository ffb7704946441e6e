#include "dockbench/io/frame_reader.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <filesystem>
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
  bool more = false;
  std::string name, error;
  cv::Mat image;
};

// One worker reading ahead into a bounded queue.
class ReadAheadState {
 public:
  ReadAheadState(FrameReader next, int depth) : next_(std::move(next)), depth_(depth) {}
  ~ReadAheadState() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    if (worker_.joinable()) worker_.join();
  }

  bool Next(std::string* name, cv::Mat* image, std::string* error) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!worker_.joinable()) worker_ = std::thread([this] { Run(); });
    changed_.wait(lock, [this] { return !queue_.empty(); });
    Frame f = std::move(queue_.front());
    queue_.pop_front();
    if (f.more)
      changed_.notify_all();  // room for the next
    else
      queue_.push_front(Frame{});  // the end stays the end
    *name = std::move(f.name);
    *image = std::move(f.image);
    *error = std::move(f.error);
    return f.more;
  }

 private:
  void Run() {
    while (true) {
      Frame f;
      bool last = false;
      try {
        f.more = next_(&f.name, &f.image, &f.error);
      } catch (const std::exception& e) {
        // Not this thread's to end the process: the frame says it, the
        // stream ends.
        f = Frame{true, "", std::string("read failed: ") + e.what(), cv::Mat()};
        last = true;
      }
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock,
                    [this] { return stop_ || static_cast<int>(queue_.size()) < depth_; });
      if (stop_) return;
      const bool more = f.more;
      queue_.push_back(std::move(f));
      if (last) queue_.push_back(Frame{});
      changed_.notify_all();
      if (!more || last) return;
    }
  }

  FrameReader next_;
  const int depth_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Frame> queue_;
  bool stop_ = false;
  std::thread worker_;  // started by the first Next, so a reader never read costs nothing
};

}  // namespace

FrameReader ReadAhead(FrameReader next, int depth) {
  auto state = std::make_shared<ReadAheadState>(std::move(next), std::max(depth, 1));
  return [state](std::string* name, cv::Mat* image, std::string* error) {
    return state->Next(name, image, error);
  };
}

}  // namespace dockbench::io
