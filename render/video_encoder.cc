#include "render/video_encoder.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <condition_variable>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace gearsim::render {
namespace {

constexpr std::size_t kMaxQueued = 4;

std::string AvError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

}  // namespace

struct VideoEncoder::Impl {
  std::filesystem::path path, partial;
  VideoSettings settings;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* scaler = nullptr;
  std::int64_t next_pts = 0;
  int pushed = 0;
  bool finished = false;

  std::mutex mutex;
  std::condition_variable changed;
  std::deque<Image> queue;
  bool closing = false;
  std::string worker_error;
  std::thread worker;
  std::function<void(Image&)> prepare;

  [[noreturn]] void Fail(const std::string& what, int code) const {
    throw std::runtime_error(path.string() + ": " + what + (code ? ": " + AvError(code) : ""));
  }

  Impl(const std::filesystem::path& p, const VideoSettings& s, std::function<void(Image&)> f)
      : path(p), partial(p.string() + ".partial"), settings(s), prepare(std::move(f)) {
    if (s.width % 2 || s.height % 2 || s.width < 16 || s.height < 16) {
      Fail("video size must be even and at least 16x16", 0);
    }
    if (s.fps < 1 || s.fps > 240) Fail("fps must be in 1..240", 0);
    if (s.crf < 0 || s.crf > 51) Fail("crf must be in 0..51", 0);
    av_log_set_level(AV_LOG_ERROR);  // libx264's statistics are not for the user's terminal
    int code = avformat_alloc_output_context2(&format, nullptr, "mp4", partial.c_str());
    if (code < 0) Fail("cannot create the MP4 container", code);
    const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
    if (!h264) h264 = avcodec_find_encoder(AV_CODEC_ID_H264);
    if (!h264) Fail("no H.264 encoder in this libavcodec", 0);
    stream = avformat_new_stream(format, nullptr);
    codec = avcodec_alloc_context3(h264);
    codec->width = s.width;
    codec->height = s.height;
    codec->pix_fmt = AV_PIX_FMT_YUV420P;
    codec->time_base = {1, s.fps};
    codec->framerate = {s.fps, 1};
    codec->gop_size = 2 * s.fps;
    // One encoder thread: the frames are deterministic and the other core renders.
    codec->thread_count = 1;
    if (format->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    av_opt_set(codec->priv_data, "preset", s.preset.c_str(), 0);
    av_opt_set(codec->priv_data, "crf", std::to_string(s.crf).c_str(), 0);
    if ((code = avcodec_open2(codec, h264, nullptr)) < 0) {
      Fail("cannot open the H.264 encoder (preset '" + s.preset + "'?)", code);
    }
    avcodec_parameters_from_context(stream->codecpar, codec);
    stream->time_base = codec->time_base;
    if ((code = avio_open(&format->pb, partial.c_str(), AVIO_FLAG_WRITE)) < 0) {
      Fail("cannot open for writing", code);
    }
    if ((code = avformat_write_header(format, nullptr)) < 0) Fail("cannot write the header", code);
    frame = av_frame_alloc();
    frame->format = AV_PIX_FMT_YUV420P;
    frame->width = s.width;
    frame->height = s.height;
    if ((code = av_frame_get_buffer(frame, 0)) < 0) Fail("cannot allocate a frame", code);
    packet = av_packet_alloc();
    scaler = sws_getContext(s.width, s.height, AV_PIX_FMT_RGB24, s.width, s.height,
                            AV_PIX_FMT_YUV420P, SWS_BICUBIC, nullptr, nullptr, nullptr);
    if (!scaler) Fail("cannot create the RGB to YUV converter", 0);
    worker = std::thread([this] { Work(); });
  }

  ~Impl() {
    {
      std::lock_guard lock(mutex);
      closing = true;
    }
    changed.notify_all();
    if (worker.joinable()) worker.join();
    sws_freeContext(scaler);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
    if (!finished) std::filesystem::remove(partial);
  }

  // Sends one frame (or the flush when null) and writes every packet the encoder has ready.
  void Encode(AVFrame* input) {
    int code = avcodec_send_frame(codec, input);
    if (code < 0) Fail("encoding failed", code);
    while ((code = avcodec_receive_packet(codec, packet)) >= 0) {
      packet->duration = 1;  // one frame, so the file's duration counts the last one too
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      if ((code = av_interleaved_write_frame(format, packet)) < 0) Fail("write failed", code);
    }
    if (code != AVERROR(EAGAIN) && code != AVERROR_EOF) Fail("encoding failed", code);
  }

  void Convert(const Image& image) {
    av_frame_make_writable(frame);
    const std::uint8_t* source[1] = {image.rgb.data()};
    const int stride[1] = {3 * image.width};
    sws_scale(scaler, source, stride, 0, image.height, frame->data, frame->linesize);
    frame->pts = next_pts++;
  }

  void Work() {
    for (;;) {
      Image image;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return closing || !queue.empty(); });
        if (queue.empty()) return;
        image = std::move(queue.front());
        queue.pop_front();
      }
      changed.notify_all();
      try {
        if (prepare) prepare(image);
        Convert(image);
        Encode(frame);
      } catch (const std::exception& e) {
        std::lock_guard lock(mutex);
        worker_error = e.what();
        queue.clear();
        closing = true;
        return;
      }
    }
  }

  void Push(Image image) {
    if (image.width != settings.width || image.height != settings.height) {
      Fail("frame size differs from the video size", 0);
    }
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return queue.size() < kMaxQueued || closing; });
    if (!worker_error.empty()) throw std::runtime_error(worker_error);
    queue.push_back(std::move(image));
    ++pushed;
    lock.unlock();
    changed.notify_all();
  }

  void Finish() {
    {
      std::lock_guard lock(mutex);
      closing = true;
    }
    changed.notify_all();
    worker.join();
    if (!worker_error.empty()) throw std::runtime_error(worker_error);
    Encode(nullptr);
    int code = av_write_trailer(format);
    if (code < 0) Fail("cannot write the trailer", code);
    avio_closep(&format->pb);
    std::filesystem::rename(partial, path);
    finished = true;
  }
};

VideoEncoder::VideoEncoder(const std::filesystem::path& path, const VideoSettings& settings,
                           std::function<void(Image&)> prepare)
    : impl_(std::make_unique<Impl>(path, settings, std::move(prepare))) {}
VideoEncoder::~VideoEncoder() = default;
void VideoEncoder::Push(Image frame) { impl_->Push(std::move(frame)); }
void VideoEncoder::Finish() { impl_->Finish(); }
int VideoEncoder::frames_pushed() const { return impl_->pushed; }

}  // namespace gearsim::render
