// io::ReadAhead: the frames of a reader decoded on a thread of their own,
// handed out in the reader's order, errors and the end included.
#include "dockbench/io/frame_reader.h"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <stdexcept>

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

}  // namespace
}  // namespace dockbench::io
