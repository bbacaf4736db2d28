#include "apps/render/video.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "apps/io/write_error.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace quadsim {
namespace {

// libav's text for `code`; a full disk or quota in quadsim's words (apps/io/write_error.h).
std::string AvError(int code) {
  if (code == AVERROR(ENOSPC) || code == AVERROR(EDQUOT)) return WriteFailureText(AVUNERROR(code));
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof(buf));
  return buf;
}

}  // namespace

struct VideoWriter::Impl {
  AVFormatContext* fmt = nullptr;
  AVCodecContext* enc = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;  // yuv420p, owned buffers
  AVPacket* pkt = nullptr;
  SwsContext* sws = nullptr;
  bool header_written = false;

  // encoder thread: frames in `queue` (oldest first), spare buffers in `spare`
  std::thread worker;
  std::mutex mu;
  std::condition_variable cv_work, cv_space;
  std::deque<std::vector<uint8_t>> queue;
  std::vector<std::vector<uint8_t>> spare;
  bool stop = false;        // no more frames: finish the queue and exit
  std::string error;        // the first encoder error ("" none)
  int encoded = 0;          // frames encoded by the worker
};

namespace {

// "<path>.tmp.<pid>.<n>": unique per process and writer, so two runs (or two writers of one
// process) never share a temporary file.
std::string TempName(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

}  // namespace

VideoWriter::VideoWriter(const std::string& path, int width, int height,
                         const VideoOptions& options)
    : path_(path), tmp_path_(TempName(path)), width_(width), height_(height), options_(options) {
  if (path.empty()) throw std::invalid_argument("VideoWriter: empty path");
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0) {
    throw std::invalid_argument("VideoWriter(" + path + "): width and height must be positive "
                                "and even for yuv420p, got " + std::to_string(width) + "x" +
                                std::to_string(height));
  }
  if (options.fps <= 0) throw std::invalid_argument("VideoWriter: fps must be positive");
  if (options.crf < 0 || options.crf > 51) {
    throw std::invalid_argument("VideoWriter: crf must be in [0, 51]");
  }
  const bool verbose = options.verbose || std::getenv("QUADSIM_AV_VERBOSE") != nullptr;
  av_log_set_level(verbose ? AV_LOG_INFO : AV_LOG_ERROR);
  impl_ = std::make_unique<Impl>();
  Impl& im = *impl_;

  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (codec == nullptr) codec = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (codec == nullptr) Fail("no H.264 encoder in libavcodec");
  encoder_name_ = codec->name;

  // the temporary name has no .mp4 extension: name the muxer explicitly
  int rc = avformat_alloc_output_context2(&im.fmt, nullptr, "mp4", tmp_path_.c_str());
  if (rc < 0 || im.fmt == nullptr) Fail("cannot create the MP4 muxer: " + AvError(rc));

  im.enc = avcodec_alloc_context3(codec);
  if (im.enc == nullptr) Fail("out of memory");
  im.enc->width = width;
  im.enc->height = height;
  im.enc->pix_fmt = AV_PIX_FMT_YUV420P;
  im.enc->time_base = AVRational{1, options.fps};
  im.enc->framerate = AVRational{options.fps, 1};
  im.enc->gop_size = 2 * options.fps;  // a key frame every 2 s for seeking
  im.enc->thread_count = options.threads;
  im.enc->color_range = AVCOL_RANGE_MPEG;
  im.enc->colorspace = AVCOL_SPC_BT709;
  im.enc->color_primaries = AVCOL_PRI_BT709;
  im.enc->color_trc = AVCOL_TRC_BT709;
  if (im.fmt->oformat->flags & AVFMT_GLOBALHEADER) im.enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;

  AVDictionary* codec_opts = nullptr;
  if (encoder_name_ == "libx264") {
    av_dict_set(&codec_opts, "preset", options.preset.c_str(), 0);
    av_dict_set(&codec_opts, "crf", std::to_string(options.crf).c_str(), 0);
    // x264 threads: frame threading adds latency but no frames are lost (flushed at Close)
    av_dict_set(&codec_opts, "profile", "high", 0);
  }
  rc = avcodec_open2(im.enc, codec, &codec_opts);
  av_dict_free(&codec_opts);
  if (rc < 0) Fail("cannot open encoder " + encoder_name_ + ": " + AvError(rc));

  im.stream = avformat_new_stream(im.fmt, nullptr);
  if (im.stream == nullptr) Fail("cannot add a video stream");
  im.stream->time_base = im.enc->time_base;
  im.stream->avg_frame_rate = im.enc->framerate;
  rc = avcodec_parameters_from_context(im.stream->codecpar, im.enc);
  if (rc < 0) Fail("cannot set stream parameters: " + AvError(rc));

  rc = avio_open(&im.fmt->pb, tmp_path_.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) Fail("cannot open " + tmp_path_ + " for writing: " + AvError(rc));
  AVDictionary* mux_opts = nullptr;
  // moov atom at the front so browsers can start playing before the whole file has loaded
  av_dict_set(&mux_opts, "movflags", "+faststart", 0);
  rc = avformat_write_header(im.fmt, &mux_opts);
  av_dict_free(&mux_opts);
  if (rc < 0) Fail("cannot write the MP4 header: " + AvError(rc));
  im.header_written = true;

  im.frame = av_frame_alloc();
  im.pkt = av_packet_alloc();
  if (im.frame == nullptr || im.pkt == nullptr) Fail("out of memory");
  im.frame->format = AV_PIX_FMT_YUV420P;
  im.frame->width = width;
  im.frame->height = height;
  rc = av_frame_get_buffer(im.frame, 0);
  if (rc < 0) Fail("cannot allocate a frame: " + AvError(rc));

  im.sws = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                          SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (im.sws == nullptr) Fail("cannot create the RGB24 to YUV420P converter");
  // BT.709 coefficients, limited range, matching the stream's colour tags
  const int* coeffs = sws_getCoefficients(SWS_CS_ITU709);
  sws_setColorspaceDetails(im.sws, coeffs, /*srcRange=*/1, coeffs, /*dstRange=*/0, 0, 1 << 16,
                           1 << 16);
  if (options.queue > 0) im.worker = std::thread([this] { WorkerLoop(); });
}

std::string VideoWriter::Encode(const uint8_t* rgb24, int index) {
  Impl& im = *impl_;
  // the encoder may still hold a reference to the previous frame's buffers
  int rc = av_frame_make_writable(im.frame);
  if (rc < 0) return "cannot make the frame writable: " + AvError(rc);
  const uint8_t* src[1] = {rgb24};
  const int src_stride[1] = {3 * width_};
  sws_scale(im.sws, src, src_stride, 0, height_, im.frame->data, im.frame->linesize);
  im.frame->pts = index;
  rc = avcodec_send_frame(im.enc, im.frame);
  if (rc < 0) return "encoding frame " + std::to_string(index) + " failed: " + AvError(rc);
  rc = Drain(false);
  if (rc < 0) return "writing packets failed: " + AvError(rc);
  return "";
}

void VideoWriter::WorkerLoop() {
  Impl& im = *impl_;
  std::unique_lock<std::mutex> lock(im.mu);
  while (true) {
    im.cv_work.wait(lock, [&] { return im.stop || !im.queue.empty(); });
    if (im.queue.empty()) return;  // stop and nothing left
    std::vector<uint8_t> buf = std::move(im.queue.front());
    im.queue.pop_front();
    const int index = im.encoded;
    const bool failed = !im.error.empty();
    lock.unlock();
    // after an error the remaining frames are dropped (the video is discarded anyway)
    const std::string error = failed ? std::string() : Encode(buf.data(), index);
    lock.lock();
    if (!error.empty() && im.error.empty()) im.error = error;
    ++im.encoded;
    im.spare.push_back(std::move(buf));
    im.cv_space.notify_one();
  }
}

void VideoWriter::StopWorker() {
  if (impl_ == nullptr || !impl_->worker.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    impl_->stop = true;
  }
  impl_->cv_work.notify_one();
  impl_->worker.join();
}

VideoWriter::~VideoWriter() {
  if (state_ == State::kOpen) Abort();
  Cleanup();
}

void VideoWriter::Cleanup() {
  if (impl_ == nullptr) return;
  StopWorker();
  Impl& im = *impl_;
  sws_freeContext(im.sws);
  im.sws = nullptr;
  av_frame_free(&im.frame);
  av_packet_free(&im.pkt);
  avcodec_free_context(&im.enc);
  if (im.fmt != nullptr) {
    if (im.fmt->pb != nullptr) avio_closep(&im.fmt->pb);
    avformat_free_context(im.fmt);
    im.fmt = nullptr;
  }
}

void VideoWriter::Abort() {
  if (state_ == State::kClosed && close_ok_) return;  // the video is final: keep it
  if (impl_ != nullptr) {
    // the encoder thread drops what is still queued
    std::lock_guard<std::mutex> lock(impl_->mu);
    if (impl_->error.empty()) impl_->error = "aborted";
  }
  Cleanup();
  std::remove(tmp_path_.c_str());
  if (state_ == State::kOpen) state_ = State::kFailed;
}

void VideoWriter::Fail(const std::string& message) {
  Cleanup();
  std::remove(tmp_path_.c_str());
  state_ = State::kFailed;
  throw std::runtime_error("VideoWriter(" + path_ + "): " + message);
}

int VideoWriter::Drain(bool flushing) {
  Impl& im = *impl_;
  while (true) {
    int rc = avcodec_receive_packet(im.enc, im.pkt);
    if (rc == AVERROR(EAGAIN) && !flushing) return 0;
    if (rc == AVERROR_EOF) return 0;
    if (rc < 0) return rc;
    // one frame per codec tick: duration 1 in 1/fps, so the file lasts exactly frames/fps
    if (im.pkt->duration == 0) im.pkt->duration = 1;
    av_packet_rescale_ts(im.pkt, im.enc->time_base, im.stream->time_base);
    im.pkt->stream_index = im.stream->index;
    rc = av_interleaved_write_frame(im.fmt, im.pkt);  // takes the packet's reference
    if (rc < 0) return rc;
  }
}

void VideoWriter::WriteFrame(const std::vector<uint8_t>& rgb24) {
  const size_t expected = static_cast<size_t>(width_) * height_ * 3;
  if (rgb24.size() != expected) {
    throw std::invalid_argument("VideoWriter::WriteFrame: frame has " +
                                std::to_string(rgb24.size()) + " bytes, expected " +
                                std::to_string(expected));
  }
  WriteFrame(rgb24.data());
}

void VideoWriter::WriteFrame(const uint8_t* rgb24) {
  if (state_ != State::kOpen) {
    throw std::runtime_error("VideoWriter(" + path_ + "): WriteFrame after Close or failure");
  }
  if (rgb24 == nullptr) throw std::invalid_argument("VideoWriter::WriteFrame: null frame");
  Impl& im = *impl_;
  if (!im.worker.joinable()) {
    const std::string error = Encode(rgb24, frames_written_);
    if (!error.empty()) Fail(error);
    ++frames_written_;
    return;
  }
  const size_t bytes = static_cast<size_t>(width_) * height_ * 3;
  std::vector<uint8_t> buf;
  {
    std::unique_lock<std::mutex> lock(im.mu);
    im.cv_space.wait(lock, [&] {
      return !im.error.empty() || static_cast<int>(im.queue.size()) < options_.queue;
    });
    if (!im.error.empty()) {
      const std::string error = im.error;
      lock.unlock();
      Fail(error);
    }
    if (!im.spare.empty()) {
      buf = std::move(im.spare.back());
      im.spare.pop_back();
    }
  }
  buf.resize(bytes);
  std::memcpy(buf.data(), rgb24, bytes);
  {
    std::lock_guard<std::mutex> lock(im.mu);
    im.queue.push_back(std::move(buf));
  }
  im.cv_work.notify_one();
  ++frames_written_;
}

bool VideoWriter::Close(std::string* error) {
  if (state_ == State::kClosed || state_ == State::kFailed) {
    if (error != nullptr) {
      *error = state_ == State::kFailed && close_error_.empty()
                   ? "VideoWriter(" + path_ + "): writer failed earlier"
                   : close_error_;
    }
    return close_ok_;
  }
  Impl& im = *impl_;
  StopWorker();  // encodes what is queued
  std::string message = im.error;
  int rc = 0;
  if (message.empty()) {
    rc = avcodec_send_frame(im.enc, nullptr);  // enter draining mode
    if (rc < 0) message = "flushing the encoder failed: " + AvError(rc);
  }
  if (message.empty()) {
    rc = Drain(true);
    if (rc < 0) message = "writing packets failed: " + AvError(rc);
  }
  if (message.empty()) {
    rc = av_write_trailer(im.fmt);  // with +faststart this also moves the moov atom
    if (rc < 0) message = "writing the MP4 trailer failed: " + AvError(rc);
  }
  if (message.empty()) {
    rc = avio_closep(&im.fmt->pb);
    if (rc < 0) message = "closing " + tmp_path_ + " failed: " + AvError(rc);
  }
  Cleanup();
  if (message.empty() && std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    message = "cannot rename " + tmp_path_ + " to " + path_;
  }
  if (!message.empty()) {
    std::remove(tmp_path_.c_str());
    close_error_ = "VideoWriter(" + path_ + "): " + message;
    close_ok_ = false;
    state_ = State::kFailed;
    if (error != nullptr) *error = close_error_;
    return false;
  }
  close_ok_ = true;
  state_ = State::kClosed;
  return true;
}

}  // namespace quadsim
