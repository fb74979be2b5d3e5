#include "replay/dataset/video_writer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
}

#include <cmath>
#include <cstring>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "twin/atomic_file.h"

namespace egotwin::replay {

using twin::AtomicFile;

namespace {

const VideoCodec kAv1{"av1", "libsvtav1"};
const VideoCodec kH264{"h264", "libx264"};

// libx264's frame threads: a fixed count, since x264's output depends on it
// (it is deterministic for a given count; 0 would take the machine's cores).
constexpr int kX264Threads = 4;

std::string avError(int code) {
  char b[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, b, sizeof b);
  return b;
}

// FFmpeg logs at "info" by default and libx264 and SVT-AV1 report their
// settings there; warnings and errors still show (LeRobot, too, sets libav's
// log level to WARNING while encoding). SVT-AV1 logs through its own
// SVT_LOG variable (1: errors), set only where the user has not.
void quietLogs() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_WARNING);
    setenv("SVT_LOG", "1", 0);
  });
}

// BT.601 studio-swing luma of one RGB pixel, 16-bit fixed point:
// 16 + 219/255 (0.299 R + 0.587 G + 0.114 B), rounded; 16..235.
inline std::uint8_t luma(const std::uint8_t* p) {
  return static_cast<std::uint8_t>((16829 * p[0] + 33039 * p[1] + 6416 * p[2] + (16 << 16) + 32768) >> 16);
}

// RGB24 (even width and height) into yuv420p: BT.601, limited range (what
// swscale's default and LeRobot's PyAV conversion give), each chroma sample
// from the mean of its 2x2 pixels (centred). Our own integer loop: faster
// than swscale here and the same bytes on every CPU.
void rgbToYuv420p(const std::uint8_t* rgb, int width, int height, AVFrame& f) {
  const std::size_t row = std::size_t(width) * 3;
  for (int y = 0; y < height; y += 2) {
    const std::uint8_t* a = rgb + std::size_t(y) * row;
    const std::uint8_t* b = a + row;
    std::uint8_t* y0 = f.data[0] + std::size_t(y) * f.linesize[0];
    std::uint8_t* y1 = y0 + f.linesize[0];
    std::uint8_t* u = f.data[1] + std::size_t(y / 2) * f.linesize[1];
    std::uint8_t* v = f.data[2] + std::size_t(y / 2) * f.linesize[2];
    for (int x = 0; x < width; ++x) {
      y0[x] = luma(a + 3 * x);
      y1[x] = luma(b + 3 * x);
    }
    for (int x = 0; x < width / 2; ++x) {
      const std::uint8_t *p = a + 6 * x, *q = b + 6 * x;
      const int r = p[0] + p[3] + q[0] + q[3], g = p[1] + p[4] + q[1] + q[4], bl = p[2] + p[5] + q[2] + q[5];
      // 128 + 224/255 (B - Y') / 1.772 and (R - Y') / 1.402 of the 4-pixel sums (>> 2 more).
      u[x] = static_cast<std::uint8_t>((-9714 * r - 19070 * g + 28784 * bl + (128 << 18) + (1 << 17)) >> 18);
      v[x] = static_cast<std::uint8_t>((28784 * r - 24103 * g - 4681 * bl + (128 << 18) + (1 << 17)) >> 18);
    }
  }
}

}  // namespace

std::vector<VideoCodec> videoCodecCandidates(VideoCodecChoice choice) {
  switch (choice) {
    case VideoCodecChoice::kAv1: return {kAv1};
    case VideoCodecChoice::kH264: return {kH264};
    case VideoCodecChoice::kAuto: break;
  }
  return {kAv1, kH264};
}

VideoCodec findVideoCodec(VideoCodecChoice choice) {
  std::string tried;
  for (const VideoCodec& c : videoCodecCandidates(choice)) {
    if (avcodec_find_encoder_by_name(c.encoder.c_str())) return c;
    tried += (tried.empty() ? "" : ", ") + c.encoder;
  }
  throw std::runtime_error("video: this FFmpeg has none of the encoders tried (" + tried +
                           "); install FFmpeg with libsvtav1 or libx264");
}

VideoCodec videoCodecOfEncoder(const std::string& encoder) {
  for (const VideoCodec& c : {kAv1, kH264}) {
    if (c.encoder != encoder) continue;
    if (!avcodec_find_encoder_by_name(encoder.c_str()))
      throw std::runtime_error("video: this FFmpeg has no encoder " + encoder);
    return c;
  }
  throw std::runtime_error("video: encoder '" + encoder + "' is not one of libsvtav1, libx264");
}

struct Mp4Writer::Impl {
  AtomicFile file;  // declared first: FFmpeg closes the file before the temporary goes
  AVRational rate;  // frames per second
  VideoCodec codec;
  AVFormatContext* format = nullptr;
  AVCodecContext* encoder = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  std::size_t sent = 0;  // frames given to the encoder
  bool ended = false;    // the end of stream given

  Impl(std::string path, double fps, VideoCodec c)
      : file(std::move(path), AtomicFile::TemporaryName::kKeepExtension), codec(std::move(c)) {
    if (!(fps > 0) || !std::isfinite(fps)) throw std::invalid_argument(file.path() + ": video fps must be positive");
    rate = av_d2q(fps, 1001000);
  }
  ~Impl() { release(); }

  // Ends the encoder's stream, its packets dropped. SVT-AV1 never answers
  // the end of a stream it was given no frame of (and complains when closed
  // without one): a never-fed encoder gets one frame first, dropped too.
  void drainAndDrop() {
    if (sent == 0 && frame && av_frame_make_writable(frame) >= 0) {
      for (int plane = 0; plane < 3; ++plane)
        std::memset(frame->data[plane], plane == 0 ? 16 : 128,
                    std::size_t(frame->linesize[plane]) * (plane == 0 ? frame->height : (frame->height + 1) / 2));
      frame->pts = 0;
      if (avcodec_send_frame(encoder, frame) >= 0) ++sent;
    }
    if (sent > 0 && avcodec_send_frame(encoder, nullptr) >= 0)
      while (avcodec_receive_packet(encoder, packet) >= 0) av_packet_unref(packet);
    ended = true;
  }

  void fail(const std::string& what, int code = 0) const {
    throw std::runtime_error(file.path() + ": " + what + (code < 0 ? ": " + avError(code) : std::string()));
  }

  void release() {
    // An unfinished video: the encoder drained and its packets dropped, as
    // SVT-AV1 expects an end of stream before it is closed.
    if (encoder && packet && !ended) drainAndDrop();
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&encoder);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
      format = nullptr;
    }
  }

  void openEncoder(int width, int height) {
    const AVCodec* found = avcodec_find_encoder_by_name(codec.encoder.c_str());
    if (!found) fail("this FFmpeg has no encoder " + codec.encoder);
    encoder = avcodec_alloc_context3(found);
    if (!encoder) fail("cannot allocate a " + codec.encoder + " encoder");
    encoder->width = width;
    encoder->height = height;
    encoder->pix_fmt = AV_PIX_FMT_YUV420P;
    encoder->time_base = av_inv_q(rate);  // pts = frame index
    encoder->framerate = rate;
    encoder->gop_size = 2;  // LeRobot's g: every 2nd frame a keyframe, for random access
    // rgbToYuv420p's colours: BT.601, limited range; said so in the stream.
    encoder->colorspace = AVCOL_SPC_SMPTE170M;
    encoder->color_range = AVCOL_RANGE_MPEG;
    encoder->flags |= AV_CODEC_FLAG_BITEXACT;
    if (format->oformat->flags & AVFMT_GLOBALHEADER) encoder->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* options = nullptr;
    av_dict_set(&options, "crf", "30", 0);
    if (codec.encoder == "libsvtav1") {
      // LeRobot's preset for libsvtav1 and its fast_decode 0. SVT-AV1's
      // output does not depend on its thread count (tested), so it keeps
      // its default, every core.
      av_dict_set(&options, "preset", "12", 0);
      av_dict_set(&options, "svtav1-params", "fast-decode=0", 0);
    } else {
      encoder->thread_count = kX264Threads;
    }
    const int r = avcodec_open2(encoder, found, &options);
    av_dict_free(&options);
    if (r < 0) fail("cannot open the " + codec.encoder + " encoder", r);
  }

  void open(int width, int height) {
    if (format) fail("the video is open already");
    if (width <= 0 || height <= 0 || width % 2 || height % 2)
      fail("frames of " + std::to_string(width) + "x" + std::to_string(height) +
           " px; yuv420p video needs even, positive sizes");
    // SVT-AV1 1.4 refuses smaller sources (its "Source Width must be at least 64").
    if (codec.encoder == "libsvtav1" && (width < 64 || height < 64))
      fail("libsvtav1 needs frames of at least 64x64 px, not " + std::to_string(width) + "x" +
           std::to_string(height) + "; choose h264 for smaller ones");
    quietLogs();
    try {
      start(width, height);
    } catch (...) {
      release();  // not open: finish() writes nothing, a later frame tries again
      throw;
    }
  }

  void start(int width, int height) {
    int r = avformat_alloc_output_context2(&format, nullptr, "mp4", file.temporaryPath().c_str());
    if (r < 0 || !format) fail("cannot set up an MP4 muxer", r);
    format->flags |= AVFMT_FLAG_BITEXACT;  // no "encoder" tag naming libavformat's version
    openEncoder(width, height);
    stream = avformat_new_stream(format, nullptr);
    if (!stream) fail("cannot add a video stream");
    stream->time_base = encoder->time_base;
    stream->avg_frame_rate = rate;
    r = avcodec_parameters_from_context(stream->codecpar, encoder);
    if (r < 0) fail("cannot set the stream's parameters", r);
    r = avio_open(&format->pb, file.temporaryPath().c_str(), AVIO_FLAG_WRITE);
    if (r < 0) fail("cannot open " + file.temporaryPath() + " for writing", r);
    r = avformat_write_header(format, nullptr);
    if (r < 0) fail("cannot write the MP4 header", r);

    frame = av_frame_alloc();
    packet = av_packet_alloc();
    if (!frame || !packet) fail("out of memory");
    frame->format = encoder->pix_fmt;
    frame->width = width;
    frame->height = height;
    frame->colorspace = encoder->colorspace;
    frame->color_range = encoder->color_range;
    r = av_frame_get_buffer(frame, 0);
    if (r < 0) fail("cannot allocate a frame", r);
  }

  // Sends `f` (null: the end) and writes every packet the encoder gives back.
  void encode(const AVFrame* f) {
    int r = avcodec_send_frame(encoder, f);
    if (r < 0) fail("the " + codec.encoder + " encoder refused a frame", r);
    if (f)
      ++sent;
    else
      ended = true;
    for (;;) {
      r = avcodec_receive_packet(encoder, packet);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      if (r < 0) fail("the " + codec.encoder + " encoder failed", r);
      av_packet_rescale_ts(packet, encoder->time_base, stream->time_base);
      packet->stream_index = stream->index;
      r = av_interleaved_write_frame(format, packet);  // takes the packet's data
      if (r < 0) fail("cannot write a video packet", r);
    }
  }

  void add(const render::Image& image, std::size_t index) {
    if (image.channels != 3 || image.data.size() != std::size_t(image.width) * image.height * 3)
      fail("a frame that is not " + std::to_string(image.width) + "x" + std::to_string(image.height) + " RGB");
    if (!format) open(image.width, image.height);
    if (image.width != encoder->width || image.height != encoder->height)
      fail("a frame of " + std::to_string(image.width) + "x" + std::to_string(image.height) + " px in a video of " +
           std::to_string(encoder->width) + "x" + std::to_string(encoder->height));
    // The encoder may still hold the last frame's buffer.
    int r = av_frame_make_writable(frame);
    if (r < 0) fail("cannot allocate a frame", r);
    rgbToYuv420p(image.data.data(), image.width, image.height, *frame);
    frame->pts = static_cast<std::int64_t>(index);
    encode(frame);
  }

  void finish() {
    if (sent > 0)
      encode(nullptr);
    else
      drainAndDrop();  // a video of no frames
    avcodec_free_context(&encoder);  // drained: nothing for release() to flush
    const int r = av_write_trailer(format);
    if (r < 0) fail("cannot finish the MP4", r);
    const int closed = avio_closep(&format->pb);
    if (closed < 0) fail("cannot close the MP4", closed);
    release();
  }
};

Mp4Writer::Mp4Writer(std::string path, double fps, VideoCodec codec)
    : impl_(std::make_unique<Impl>(std::move(path), fps, std::move(codec))) {}

Mp4Writer::~Mp4Writer() = default;

void Mp4Writer::open(int width, int height) { impl_->open(width, height); }

void Mp4Writer::add(const render::Image& image) {
  impl_->add(image, frames_);
  ++frames_;
}

std::string Mp4Writer::finish() {
  Impl& I = *impl_;
  if (!I.format) return "";
  I.finish();
  I.file.commit();
  return I.codec.name;
}

}  // namespace egotwin::replay
