// libdockbench_video.so: FFmpeg's demuxers and decoders behind VideoReader.
// Through FFmpeg's own libraries, not OpenCV's videoio: videoio needs
// imgcodecs, and imgcodecs GDAL and its tree (PostgreSQL, HDF5, Poppler,
// Xerces: 244 libraries in all), whose pages were 60 of a video run's 100 MB
// resident (docs/benchmarks.md, "Memory"). The frames are videoio's, bit for
// bit: the same conversion (swscale, bicubic, to BGR) of the same decoder's
// pictures, and the same times and counts (tests/apps/video_reader_test.cpp).
#include "video_plugin.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cmath>
#include <thread>

namespace dockbench {
namespace {

double Rational(AVRational r) { return r.den ? static_cast<double>(r.num) / r.den : 0.0; }

class FfmpegReader : public VideoReader {
 public:
  ~FfmpegReader() override {
    sws_freeContext(convert_);
    av_frame_free(&bgr_);
    av_frame_free(&picture_);
    av_packet_free(&packet_);
    avcodec_free_context(&decoder_);
    avformat_close_input(&format_);
  }

  // Opens path's first video stream and its decoder; *error on failure.
  bool Open(const std::string& path, int stride, std::string* error) {
    stride_ = stride;
    const std::string cannot = path + ": cannot open as a video";
    if (avformat_open_input(&format_, path.c_str(), nullptr, nullptr) < 0 ||
        avformat_find_stream_info(format_, nullptr) < 0) {
      *error = cannot;
      return false;
    }
    const AVCodec* codec = nullptr;
    stream_ = av_find_best_stream(format_, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
    if (stream_ < 0 || !codec) {
      *error = cannot;
      return false;
    }
    const AVStream* s = format_->streams[stream_];
    decoder_ = avcodec_alloc_context3(codec);
    if (!decoder_ || avcodec_parameters_to_context(decoder_, s->codecpar) < 0) {
      *error = cannot;
      return false;
    }
    // As videoio: one decoding thread a core.
    decoder_->thread_count =
        static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    packet_ = av_packet_alloc();
    picture_ = av_frame_alloc();
    if (avcodec_open2(decoder_, codec, nullptr) < 0 || !packet_ || !picture_) {
      *error = cannot;
      return false;
    }
    time_base_ = Rational(s->time_base);
    start_ = s->start_time == AV_NOPTS_VALUE ? 0 : s->start_time;
    fps_ = Rational(s->avg_frame_rate);
    if (!(fps_ > 0.0)) fps_ = Rational(s->r_frame_rate);
    std::int64_t frames = s->nb_frames;
    if (frames <= 0 && format_->duration != AV_NOPTS_VALUE && fps_ > 0.0)
      frames = static_cast<std::int64_t>(
          std::floor(static_cast<double>(format_->duration) / AV_TIME_BASE * fps_ + 0.5));
    total_ = frames > 0 ? static_cast<int>(std::min<std::int64_t>(
                              (frames + stride - 1) / stride, 1 << 30))
                        : -1;
    return true;
  }

  int total() const override { return total_; }
  int width_px() const override { return format_->streams[stream_]->codecpar->width; }
  int height_px() const override { return format_->streams[stream_]->codecpar->height; }
  double fps() const override { return std::isfinite(fps_) && fps_ <= 1e6 ? fps_ : 0.0; }

  bool Next(cv::Mat* image) override {
    for (int skip = 0; skip < (first_ ? 0 : stride_ - 1); ++skip)
      if (!Decode()) return false;
    first_ = false;
    if (!Decode() || !Convert(image)) return false;
    const std::int64_t pts = picture_->best_effort_timestamp;
    // Through milliseconds, as videoio's CAP_PROP_POS_MSEC: the times earlier
    // runs reported, to the last bit.
    const double s = pts == AV_NOPTS_VALUE ? std::nan("")
                                           : static_cast<double>(pts - start_) *
                                                 time_base_ * 1000.0 / 1000.0;
    time_s_ = std::isfinite(s) && s >= 0.0 && s <= 1e9 ? s : std::nan("");
    return true;
  }
  double time_s() const override { return time_s_; }

 private:
  // The next picture into picture_; false at the end or when the stream
  // stops decoding (kMaxBadPackets in a row: a damaged file ends there). A
  // picture that does not decode is skipped, whether the decoder says so
  // when given its packet or, decoding on threads, when asked for a picture.
  bool Decode() {
    constexpr int kMaxBadPackets = 512;
    int bad = 0;
    while (true) {
      const int received = avcodec_receive_frame(decoder_, picture_);
      if (received == 0) return true;
      if (received == AVERROR_EOF) return false;
      if (received != AVERROR(EAGAIN)) {
        if (++bad > kMaxBadPackets) return false;
        continue;
      }
      if (drained_) return false;
      if (av_read_frame(format_, packet_) < 0) {
        drained_ = true;  // the decoder's last pictures, then the end
        avcodec_send_packet(decoder_, nullptr);
        continue;
      }
      const bool ours = packet_->stream_index == stream_;
      const int sent = ours ? avcodec_send_packet(decoder_, packet_) : 0;
      av_packet_unref(packet_);
      if (sent < 0 && ++bad > kMaxBadPackets) return false;
      if (sent >= 0 && ours) bad = 0;
    }
  }

  // To BGR as videoio converts, so that the pixels are its to the bit: at the
  // decoder's coded size into a frame whose rows FFmpeg aligns to 32 bytes,
  // then the visible part copied. swscale's vector code writes whole blocks
  // of pixels where a row has room for them and finishes a row that has none
  // in plain code, which rounds otherwise: converted straight into a 322 x
  // 242 image, its last two columns differed by up to 58.
  bool Convert(cv::Mat* image) {
    const int w = picture_->width, h = picture_->height;
    if (w <= 0 || h <= 0 || w != width_px() || h != height_px()) return false;
    const int coded_w = std::max(w, decoder_->coded_width);
    const int coded_h = std::max(h, decoder_->coded_height);
    convert_ = sws_getCachedContext(
        convert_, coded_w, coded_h, static_cast<AVPixelFormat>(picture_->format), coded_w,
        coded_h, AV_PIX_FMT_BGR24, SWS_BICUBIC, nullptr, nullptr, nullptr);
    if (!convert_) return false;
    if (!bgr_ || bgr_->width != coded_w || bgr_->height != coded_h) {
      av_frame_free(&bgr_);
      bgr_ = av_frame_alloc();
      if (!bgr_) return false;
      bgr_->format = AV_PIX_FMT_BGR24;
      bgr_->width = coded_w;
      bgr_->height = coded_h;
      if (av_frame_get_buffer(bgr_, 32) < 0) return false;
    }
    sws_scale(convert_, picture_->data, picture_->linesize, 0, coded_h, bgr_->data,
              bgr_->linesize);
    cv::Mat(h, w, CV_8UC3, bgr_->data[0], bgr_->linesize[0]).copyTo(*image);
    return true;
  }

  AVFormatContext* format_ = nullptr;
  AVCodecContext* decoder_ = nullptr;
  SwsContext* convert_ = nullptr;
  AVFrame* bgr_ = nullptr;  // the conversion's, at the coded size
  AVPacket* packet_ = nullptr;
  AVFrame* picture_ = nullptr;
  int stream_ = -1, stride_ = 1, total_ = -1;
  std::int64_t start_ = 0;
  double time_base_ = 0.0, fps_ = 0.0, time_s_ = std::nan("");
  bool first_ = true, drained_ = false;
};

}  // namespace

// Which build's interface this plugin has (io/plugin.h).
extern "C" __attribute__((visibility("default"))) const char* DockbenchPluginAbi() {
  return DOCKBENCH_PLUGIN_ABI;
}

extern "C" VideoReader* DockbenchOpenVideo(const std::string& path, int stride,
                                           std::string* error) {
  // FFmpeg logs its own complaints to stderr: dockbench's one line says what
  // went wrong.
  av_log_set_level(AV_LOG_QUIET);
  auto reader = std::make_unique<FfmpegReader>();
  if (!reader->Open(path, stride, error)) return nullptr;
  return reader.release();
}

}  // namespace dockbench
