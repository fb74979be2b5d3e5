#include "replay/dataset/video_concat.h"

#include <filesystem>
#include <memory>
#include <stdexcept>

extern "C" {
#include <libavutil/log.h>
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
}

#include "twin/atomic_file.h"

namespace egotwin::replay {

namespace fs = std::filesystem;

namespace {

std::string avError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

struct InputCloser {
  void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
};
using Input = std::unique_ptr<AVFormatContext, InputCloser>;

// The output's context and its file, closed however the copy ends.
struct Output {
  AVFormatContext* context = nullptr;
  ~Output() {
    if (!context) return;
    if (context->pb) avio_closep(&context->pb);
    avformat_free_context(context);
  }
};

struct PacketFree {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};

Input openInput(const std::string& path, const std::string& shown, const AVInputFormat* format = nullptr,
                AVDictionary** options = nullptr) {
  // libav's "info" level has the decoders' banners and the muxer's passes;
  // warnings and errors still show (as video_writer.cc sets it).
  if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_WARNING);
  AVFormatContext* c = nullptr;
  const int r = avformat_open_input(&c, path.c_str(), format, options);
  if (r < 0) throw std::runtime_error(shown + ": cannot open it as a video (" + avError(r) + ")");
  Input in(c);
  const int s = avformat_find_stream_info(c, nullptr);
  if (s < 0) throw std::runtime_error(shown + ": cannot read its streams (" + avError(s) + ")");
  return in;
}

int videoStream(AVFormatContext* c, const std::string& shown) {
  const int s = av_find_best_stream(c, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (s < 0) throw std::runtime_error(shown + ": holds no video stream");
  return s;
}

// The concat demuxer's script, each path quoted as ffconcat asks ('\'' for a quote).
std::string concatScript(const std::vector<std::string>& segments) {
  std::string text = "ffconcat version 1.0\n";
  for (const auto& s : segments) {
    std::string quoted;
    for (char c : fs::absolute(s).string()) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    text += "file '" + quoted + "'\n";
  }
  return text;
}

void checkAlike(const std::vector<std::string>& segments) {
  const Input first = openInput(segments[0], segments[0]);
  const AVCodecParameters* a = first->streams[videoStream(first.get(), segments[0])]->codecpar;
  for (std::size_t i = 1; i < segments.size(); ++i) {
    const Input in = openInput(segments[i], segments[i]);
    const AVCodecParameters* b = in->streams[videoStream(in.get(), segments[i])]->codecpar;
    if (a->codec_id != b->codec_id || a->width != b->width || a->height != b->height || a->format != b->format)
      throw std::runtime_error(segments[i] + ": encoded unlike " + segments[0] + " (codec, size or pixel format); "
                               "only alike videos join without re-encoding");
  }
}

}  // namespace

Mp4Info probeMp4(const std::string& path) {
  const Input in = openInput(path, path);
  const AVStream* st = in->streams[videoStream(in.get(), path)];
  Mp4Info info;
  info.frames = st->nb_frames;
  info.seconds = st->duration != AV_NOPTS_VALUE ? double(st->duration) * av_q2d(st->time_base)
                                                : double(in->duration) / AV_TIME_BASE;
  info.width = st->codecpar->width;
  info.height = st->codecpar->height;
  info.codec = avcodec_get_name(st->codecpar->codec_id);
  return info;
}

void concatenateMp4(const std::vector<std::string>& segments, const std::string& out) {
  if (segments.empty()) throw std::invalid_argument("joining videos into " + out + ": no segments");
  checkAlike(segments);

  twin::AtomicFile list(out + ".ffconcat");
  twin::writeFileAtomically(list.temporaryPath(), concatScript(segments));
  AVDictionary* demux = nullptr;
  av_dict_set(&demux, "safe", "0", 0);  // absolute paths
  Input in;
  try {
    in = openInput(list.temporaryPath(), "joining videos into " + out, av_find_input_format("concat"), &demux);
  } catch (...) {
    av_dict_free(&demux);
    throw;
  }
  av_dict_free(&demux);
  const int s = videoStream(in.get(), segments[0]);
  const AVStream* is = in->streams[s];

  twin::AtomicFile file(out, twin::AtomicFile::TemporaryName::kKeepExtension);
  Output o;
  if (avformat_alloc_output_context2(&o.context, nullptr, "mp4", file.temporaryPath().c_str()) < 0 || !o.context)
    throw std::runtime_error(out + ": cannot make an MP4 muxer");
  o.context->flags |= AVFMT_FLAG_BITEXACT;  // no muxer version, no creation time: reruns give the same bytes
  AVStream* os = avformat_new_stream(o.context, nullptr);
  if (!os || avcodec_parameters_copy(os->codecpar, is->codecpar) < 0)
    throw std::runtime_error(out + ": cannot add its video stream");
  os->codecpar->codec_tag = 0;
  os->time_base = is->time_base;
  os->avg_frame_rate = is->avg_frame_rate;
  int r = avio_open(&o.context->pb, file.temporaryPath().c_str(), AVIO_FLAG_WRITE);
  if (r < 0) throw std::runtime_error(out + ": cannot write (" + avError(r) + ")");
  AVDictionary* mux = nullptr;
  av_dict_set(&mux, "movflags", "faststart", 0);
  r = avformat_write_header(o.context, &mux);
  av_dict_free(&mux);
  if (r < 0) throw std::runtime_error(out + ": cannot write the MP4 header (" + avError(r) + ")");

  std::unique_ptr<AVPacket, PacketFree> packet(av_packet_alloc());
  while ((r = av_read_frame(in.get(), packet.get())) >= 0) {
    if (packet->stream_index == s) {
      av_packet_rescale_ts(packet.get(), is->time_base, os->time_base);
      packet->stream_index = 0;
      packet->pos = -1;
      const int w = av_interleaved_write_frame(o.context, packet.get());
      if (w < 0) throw std::runtime_error(out + ": cannot write a packet (" + avError(w) + ")");
    }
    av_packet_unref(packet.get());
  }
  if (r != AVERROR_EOF) throw std::runtime_error("joining videos into " + out + ": " + avError(r));
  r = av_write_trailer(o.context);
  if (r < 0) throw std::runtime_error(out + ": cannot finish the MP4 (" + avError(r) + ")");
  avio_closep(&o.context->pb);
  file.commit();
}

}  // namespace egotwin::replay
