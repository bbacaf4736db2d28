// H.264 MP4 video writer (libavformat/libavcodec/libswscale): RGB24 frames in, a browser-playable
// MP4 out (yuv420p, moov atom at the front). The file appears only when Close() succeeds: frames
// are written to `path + ".tmp"`, renamed on success and deleted on any failure.
#ifndef QUADSIM_APPS_RENDER_VIDEO_H_
#define QUADSIM_APPS_RENDER_VIDEO_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace quadsim {

struct VideoOptions {
  int fps = 30;                      // frame rate [frames/s]; duration = frames / fps exactly
  int crf = 23;                      // x264 constant rate factor (0 lossless .. 51 worst)
  std::string preset = "veryfast";   // x264 preset (ultrafast .. veryslow)
  int threads = 2;                   // x264 threads
  // Frames waiting for the encoder thread: WriteFrame copies the frame into this bounded queue
  // and returns, so that rendering the next frame overlaps colour conversion and encoding of
  // this one. 0: encode in the caller's thread.
  int queue = 3;
  // libav's log (x264's banner and statistics) goes to stderr only when true or when the
  // environment variable QUADSIM_AV_VERBOSE is set; otherwise only libav errors are printed.
  // (av_log_set_level is process-wide: the last VideoWriter opened sets it.)
  bool verbose = false;
};

// Writes one MP4. Not copyable. Use from one thread (the writer has its own encoder thread).
class VideoWriter {
 public:
  // Opens the encoder and the temporary output file `path + ".tmp"`. Width and height [px] must
  // be positive and even (yuv420p). Throws std::invalid_argument for bad sizes/options and
  // std::runtime_error when no H.264 encoder is available or the file cannot be opened.
  VideoWriter(const std::string& path, int width, int height, const VideoOptions& options = {});
  // Without a successful Close(), discards the temporary file: no half-written video is left.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Encodes one RGB24 frame (top row first, width*height*3 bytes); the pixels are copied, the
  // caller may reuse its buffer at once. Throws std::runtime_error on an encoder/file error
  // (with the encoder thread: reported by the next WriteFrame or by Close; the writer is then
  // failed, the temporary file deleted, later calls throw) and std::invalid_argument for a wrong
  // buffer size.
  void WriteFrame(const uint8_t* rgb24);
  void WriteFrame(const std::vector<uint8_t>& rgb24);

  // Flushes the encoder, finishes the MP4 and renames the temporary file to `path`. Returns
  // false, with the reason in *error when given, on failure (the temporary file is deleted).
  // Calling it again returns the first result.
  bool Close(std::string* error = nullptr);
  // Discards the video: deletes the temporary file. Idempotent.
  void Abort();

  int frames_written() const { return frames_written_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const std::string& path() const { return path_; }
  const std::string& encoder_name() const { return encoder_name_; }

 private:
  struct Impl;
  void Fail(const std::string& message);  // cleans up, then throws std::runtime_error
  void Cleanup();                         // stops the encoder thread, frees all libav objects
  int Drain(bool flushing);               // sends ready packets to the muxer; <0 on error
  std::string Encode(const uint8_t* rgb24, int index);  // "" or the error
  void WorkerLoop();                      // the encoder thread
  void StopWorker();                      // lets the encoder thread finish the queue, joins

  std::string path_, tmp_path_, encoder_name_;
  int width_ = 0, height_ = 0;
  VideoOptions options_;
  int frames_written_ = 0;
  enum class State { kOpen, kClosed, kFailed } state_ = State::kOpen;
  bool close_ok_ = false;
  std::string close_error_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadsim

#endif  // QUADSIM_APPS_RENDER_VIDEO_H_
