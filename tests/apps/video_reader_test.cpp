// --video's reader (apps/video_plugin.cpp, FFmpeg's libraries) gives the
// frames, times, rate and count OpenCV's videoio gives for the same file, bit
// for bit: videos of three codecs videoio writes, odd sizes, a stride.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cli_fixture.h"
#include "video_plugin.h"

namespace dockbench {
namespace {

struct Codec {
  const char* file;
  char fourcc[5];
  int width, height;
  double fps;
};

// A moving disc over a noisy patch: every frame differs, and the noise
// makes the decoders' rounding show if the conversion differed.
void WriteVideo(const std::string& path, const Codec& codec, int frames) {
  const auto& f = codec.fourcc;
  cv::VideoWriter writer(path, cv::CAP_FFMPEG,
                         cv::VideoWriter::fourcc(f[0], f[1], f[2], f[3]), codec.fps,
                         cv::Size(codec.width, codec.height));
  ASSERT_TRUE(writer.isOpened()) << path;
  cv::RNG rng(7);
  for (int i = 0; i < frames; ++i) {
    cv::Mat frame(codec.height, codec.width, CV_8UC3, cv::Scalar(20, 40, 60));
    cv::circle(frame, {10 + 5 * i, codec.height / 2}, 12,
               cv::Scalar(255, 200, 100 + 3 * i), cv::FILLED);
    rng.fill(frame(cv::Rect(0, 0, codec.width / 3, codec.height / 3)), cv::RNG::NORMAL,
             128, 40);
    writer << frame;
  }
}

TEST_F(CliTest, VideoFramesTimesAndCountsAreVideoiosBitForBit) {
  const Codec codecs[] = {{"mjpg.avi", "MJPG", 320, 240, 10.0},
                          {"mpeg4.mp4", "mp4v", 322, 242, 29.97},
                          {"ffv1.mkv", "FFV1", 161, 121, 60.0}};
  for (const Codec& codec : codecs) {
    const std::string path = (dir / codec.file).string();
    WriteVideo(path, codec, 30);
    for (const int stride : {1, 4}) {
      SCOPED_TRACE(std::string(codec.file) + ", stride " + std::to_string(stride));
      std::string error;
      const std::unique_ptr<VideoReader> ours = OpenVideo(path, stride, &error);
      ASSERT_TRUE(ours) << error;
      cv::VideoCapture theirs(path, cv::CAP_FFMPEG);
      ASSERT_TRUE(theirs.isOpened());
      EXPECT_EQ(ours->width_px(), theirs.get(cv::CAP_PROP_FRAME_WIDTH));
      EXPECT_EQ(ours->height_px(), theirs.get(cv::CAP_PROP_FRAME_HEIGHT));
      EXPECT_EQ(ours->fps(), theirs.get(cv::CAP_PROP_FPS));
      const double count = theirs.get(cv::CAP_PROP_FRAME_COUNT);
      EXPECT_EQ(ours->total(), static_cast<int>((count + stride - 1) / stride));
      int frames = 0;
      for (cv::Mat mine, reference;; ++frames) {
        for (int skip = 0; skip < (frames ? stride - 1 : 0); ++skip) theirs.grab();
        const bool read = theirs.read(reference);
        ASSERT_EQ(ours->Next(&mine), read) << "frame " << frames;
        if (!read) break;
        ASSERT_EQ(mine.size(), reference.size());
        EXPECT_EQ(cv::norm(mine, reference, cv::NORM_INF), 0.0) << "frame " << frames;
        EXPECT_EQ(ours->time_s(), theirs.get(cv::CAP_PROP_POS_MSEC) / 1000.0)
            << "frame " << frames;
      }
      EXPECT_EQ(frames, (30 + stride - 1) / stride);
    }
  }
}

// A damaged stretch of a file (here a tenth of it zeroed, several frames'
// packets) costs the frames it held, not the rest of the video.
TEST_F(CliTest, ADamagedVideoGivesTheFramesThatDecode) {
  const std::string path = (dir / "damaged.avi").string();
  WriteVideo(path, {"damaged.avi", "MJPG", 320, 240, 10.0}, 40);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 10000u);
  std::fill(bytes.begin() + bytes.size() * 4 / 10, bytes.begin() + bytes.size() / 2,
            '\0');
  std::ofstream(path, std::ios::binary) << bytes;
  std::string error;
  const std::unique_ptr<VideoReader> video = OpenVideo(path, 1, &error);
  ASSERT_TRUE(video) << error;
  int frames = 0;
  for (cv::Mat frame; video->Next(&frame); ++frames)
    ASSERT_EQ(frame.size(), cv::Size(320, 240));
  EXPECT_GE(frames, 30);
  EXPECT_LT(frames, 40);
}

TEST_F(CliTest, AFileThatIsNoVideoIsRefusedByName) {
  const std::string text = Write("notes.avi", "not a video\n");
  std::string error;
  EXPECT_FALSE(OpenVideo(text, 1, &error));
  EXPECT_EQ(error, text + ": cannot open as a video");
}

}  // namespace
}  // namespace dockbench
