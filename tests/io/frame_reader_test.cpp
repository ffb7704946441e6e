// io::ReadAhead and io::DecodeAhead: the frames of a reader decoded on
// threads of their own, handed out in the reader's order, errors and the
// end included, never more than the stated number ahead.
#include "dockbench/io/frame_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace dockbench::io {
namespace {

// Frames "f0".."f<n-1>" of one pixel holding their index; frame 2 cannot be
// decoded.
FrameReader Counting(int n, std::shared_ptr<std::atomic<int>> reads) {
  auto index = std::make_shared<int>(0);
  return [=](std::string* name, cv::Mat* image, std::string* error) {
    error->clear();
    if (*index >= n) return false;
    ++*reads;
    const int i = (*index)++;
    *name = "f" + std::to_string(i);
    if (i == 2) {
      *image = cv::Mat();
      *error = "f2: cannot read as an image";
    } else {
      *image = cv::Mat(1, 1, CV_32SC1, cv::Scalar(i));
    }
    return true;
  };
}

TEST(ReadAhead, HandsOutEveryFrameInOrderWithItsErrorAndThenTheEnd) {
  auto reads = std::make_shared<std::atomic<int>>(0);
  const FrameReader ahead = ReadAhead(Counting(50, reads), 3);
  std::string name, error;
  cv::Mat image;
  for (int i = 0; i < 50; ++i) {
    ASSERT_TRUE(ahead(&name, &image, &error)) << i;
    EXPECT_EQ(name, "f" + std::to_string(i));
    if (i == 2) {
      EXPECT_TRUE(image.empty());
      EXPECT_EQ(error, "f2: cannot read as an image");
    } else {
      EXPECT_EQ(image.at<int>(0, 0), i);
      EXPECT_EQ(error, "");
    }
  }
  EXPECT_FALSE(ahead(&name, &image, &error));
  EXPECT_FALSE(ahead(&name, &image, &error));  // the end stays the end
  EXPECT_EQ(reads->load(), 50);
}

TEST(ReadAhead, ReadsAtMostItsDepthAheadAndStopsWhenDropped) {
  auto reads = std::make_shared<std::atomic<int>>(0);
  {
    const FrameReader ahead = ReadAhead(Counting(1000, reads), 2);
    std::string name, error;
    cv::Mat image;
    ASSERT_TRUE(ahead(&name, &image, &error));
  }  // dropped after one frame: the thread stops, nothing hangs
  EXPECT_LE(reads->load(), 4);  // the frame handed out, two queued, one in hand
  // A reader never read starts no thread and reads nothing.
  auto none = std::make_shared<std::atomic<int>>(0);
  { const FrameReader unused = ReadAhead(Counting(10, none)); }
  EXPECT_EQ(none->load(), 0);
}

TEST(ReadAhead, AReaderThatThrowsEndsTheStreamWithItsMessage) {
  auto calls = std::make_shared<int>(0);
  const FrameReader throwing = [calls](std::string* name, cv::Mat*, std::string* error) {
    error->clear();
    if ((*calls)++ == 1) throw std::runtime_error("decoder exploded");
    *name = "ok";
    return true;
  };
  const FrameReader ahead = ReadAhead(throwing);
  std::string name, error;
  cv::Mat image;
  ASSERT_TRUE(ahead(&name, &image, &error));
  EXPECT_EQ(name, "ok");
  ASSERT_TRUE(ahead(&name, &image, &error));
  EXPECT_EQ(error, "read failed: decoder exploded");
  EXPECT_FALSE(ahead(&name, &image, &error));
}

// Frames "p0".."p<n-1>" whose decode sleeps `decode_ms` (frame i: i % 3
// extra ms, so that later frames can finish first) and records how many
// decodes run at once and how far ahead of the caller they are.
struct DecodeLog {
  std::atomic<int> running{0}, most_running{0}, named{0}, handed{0}, most_ahead{0};
  std::mutex mutex;
  std::set<std::thread::id> threads;  // that decoded a frame
};
PendingFrames Sleepy(int n, int decode_ms, std::shared_ptr<DecodeLog> log) {
  auto index = std::make_shared<int>(0);
  return [=](PendingFrame* frame) {
    if (*index >= n) return false;
    const int i = (*index)++;
    log->most_ahead = std::max(log->most_ahead.load(), ++log->named - log->handed.load());
    frame->name = "p" + std::to_string(i);
    frame->decode = [=](std::string* error) {
      log->most_running = std::max(log->most_running.load(), ++log->running);
      {
        std::lock_guard<std::mutex> lock(log->mutex);
        log->threads.insert(std::this_thread::get_id());
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(decode_ms + i % 3));
      --log->running;
      if (i == 5) {
        *error = "p5: cannot read as an image";
        return cv::Mat();
      }
      error->clear();
      return cv::Mat(1, 1, CV_32SC1, cv::Scalar(i));
    };
    return true;
  };
}

// Decoding slower than the caller: helpers join and decode at once, the
// frames still come in order, and no more are held than the depth allows.
// Whether helpers decode at all depends on the scheduler: on a loaded
// machine (CI's, 7 runs in 40 under three busy loops) the caller,
// descheduled, finds its frames ready and a helper rightly idles. What this
// test holds is what cannot depend on it: the order, the errors, the end,
// the bounds. That helpers do decode where decoding is the slower is
// measured by bench/frames.py (150 PNGs: 16.9 -> 9.8 ms a frame).
TEST(DecodeAhead, SlowDecodingKeepsTheOrderAndTheBoundsWithHelpers) {
  auto log = std::make_shared<DecodeLog>();
  const FrameReader ahead = DecodeAhead(Sleepy(40, 20, log), 3, 2);
  std::string name, error;
  cv::Mat image;
  for (int i = 0; i < 40; ++i) {
    ASSERT_TRUE(ahead(&name, &image, &error)) << i;
    ++log->handed;
    EXPECT_EQ(name, "p" + std::to_string(i));
    if (i == 5) {
      EXPECT_TRUE(image.empty());
      EXPECT_EQ(error, "p5: cannot read as an image");
    } else {
      ASSERT_FALSE(image.empty()) << i;
      EXPECT_EQ(image.at<int>(0, 0), i);
      EXPECT_EQ(error, "");
    }
  }
  EXPECT_FALSE(ahead(&name, &image, &error));
  EXPECT_FALSE(ahead(&name, &image, &error));
  EXPECT_LE(log->threads.size(), 3u);
  EXPECT_LE(log->most_running.load(), 3);
  // Named ahead of the caller: the depth, one more per helper, and the
  // frame the caller was handed last (counted once it returned).
  EXPECT_LE(log->most_ahead.load(), 2 + 2 + 1);
}

// Decoding faster than the caller: one thread keeps up alone.
TEST(DecodeAhead, FastDecodingLeavesTheCoresToTheCaller) {
  auto log = std::make_shared<DecodeLog>();
  const FrameReader ahead = DecodeAhead(Sleepy(20, 0, log), 4, 2);
  std::string name, error;
  cv::Mat image;
  int frames = 0;
  while (ahead(&name, &image, &error)) {
    ++log->handed;
    EXPECT_EQ(name, "p" + std::to_string(frames++));
    std::this_thread::sleep_for(std::chrono::milliseconds(8));
  }
  EXPECT_EQ(frames, 20);
  // A helper joins after three frames waited for in a row: frames ready
  // 8 ms ahead of each call leave none waited for after the first.
  EXPECT_EQ(log->most_running.load(), 1);
  EXPECT_LE(log->most_ahead.load(), 2 + 1);
  // Dropped early, with helpers or without: nothing hangs.
  { const FrameReader dropped = DecodeAhead(Sleepy(1000, 2, log), 4, 2); }
  {
    const FrameReader dropped = DecodeAhead(Sleepy(1000, 2, log), 4, 2);
    for (int i = 0; i < 6; ++i) dropped(&name, &image, &error);
  }
}

}  // namespace
}  // namespace dockbench::io
