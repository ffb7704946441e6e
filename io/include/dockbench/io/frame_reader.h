// A source of camera frames, one at a time: image files, a video (the
// command line's, which alone links OpenCV's videoio), or a program's own.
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

}  // namespace dockbench::io
