// A source of camera frames, one at a time: image files, a video (the
// command line's, whose plugin alone reads video), or a program's own.
// The calibration views (calib/view_set.h) and pose-from-frames
// (workflow/pose_frames.h) both read through it.
#pragma once

#include <functional>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace dockbench::io {

// False at the end. A frame that cannot be decoded gives true, an empty
// image and *error ("<file>: <reason>"); otherwise *error is cleared.
using FrameReader =
    std::function<bool(std::string* name, cv::Mat* image, std::string* error)>;

// The files in the given order (ReadImageFile, unchanged depth and
// channels); a frame's name is its file name.
FrameReader ImageFileReader(std::vector<std::string> paths);

// `next` run on a thread of its own, up to `depth` frames ahead, its frames
// handed out in order: the next frame is decoded while the caller works on
// this one (on the pool footage, decoding is as long as detection through
// pose). Nothing else may call `next` meanwhile; the thread stops when the
// last copy of the returned reader goes, so it must go before what `next`
// reads from.
FrameReader ReadAhead(FrameReader next, int depth = 2);

// A frame named but not yet decoded. `decode` may run on any thread, beside
// other frames' decodes (it reads its own file only); it returns an empty
// image and *error ("<file>: <reason>") when the frame cannot be decoded.
struct PendingFrame {
  std::string name;
  std::function<cv::Mat(std::string* error)> decode;
};
// False at the end.
using PendingFrames = std::function<bool(PendingFrame* frame)>;
// A frame decoded already (a video's, read in order): its decode hands the
// image and error over, once.
PendingFrame DecodedFrame(std::string name, cv::Mat image, std::string error);

// Frames named by `next` (called in order, by one thread at a time) and
// decoded by up to `workers` threads at once, up to `depth` frames ahead of
// the caller (one more for each thread beyond the first), handed out in
// `next`'s order. One thread decodes until the caller has waited for three
// frames in a row; then another joins, up to `workers`, and decodes while
// the caller has no frame ready: a format whose decoding costs more than
// the pose (a 1280 x 960 PNG: 15 ms against 2.5) gets the cores, one that
// costs less (the pool's JPEGs, a BMP) leaves them to the caller. Threads
// as ReadAhead's.
FrameReader DecodeAhead(PendingFrames next, int workers, int depth);

}  // namespace dockbench::io
