#include "decode.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include <cmath>
#include <memory>
#include <stdexcept>

namespace phrisim::test {
namespace {

void check(int ret, const std::string& what) {
  if (ret < 0) {
    char buf[AV_ERROR_MAX_STRING_SIZE] = "";
    av_strerror(ret, buf, sizeof buf);
    throw std::runtime_error(what + ": " + buf);
  }
}

}  // namespace

DecodedVideo decode_file(const std::filesystem::path& path) {
  AVFormatContext* raw = nullptr;
  check(avformat_open_input(&raw, path.c_str(), nullptr, nullptr), "open " + path.string());
  std::unique_ptr<AVFormatContext, void (*)(AVFormatContext*)> fmt(
      raw, [](AVFormatContext* f) { avformat_close_input(&f); });
  check(avformat_find_stream_info(fmt.get(), nullptr), "stream info");
  const int si = av_find_best_stream(fmt.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  check(si, "no video stream");
  AVStream* st = fmt->streams[si];
  const AVCodec* codec = avcodec_find_decoder(st->codecpar->codec_id);
  if (!codec) throw std::runtime_error("no decoder");
  std::unique_ptr<AVCodecContext, void (*)(AVCodecContext*)> dec(
      avcodec_alloc_context3(codec), [](AVCodecContext* c) { avcodec_free_context(&c); });
  check(avcodec_parameters_to_context(dec.get(), st->codecpar), "parameters");
  check(avcodec_open2(dec.get(), codec, nullptr), "open decoder");

  DecodedVideo out;
  out.codec = codec->name;
  const char* pf = av_get_pix_fmt_name(static_cast<AVPixelFormat>(st->codecpar->format));
  out.pixel_format = pf ? pf : "";
  out.width = st->codecpar->width;
  out.height = st->codecpar->height;
  out.container_duration =
      fmt->duration == AV_NOPTS_VALUE ? -1 : static_cast<double>(fmt->duration) / AV_TIME_BASE;
  out.stream_duration = st->duration == AV_NOPTS_VALUE ? -1 : st->duration * av_q2d(st->time_base);
  out.frame_rate = av_q2d(st->avg_frame_rate);

  std::unique_ptr<AVFrame, void (*)(AVFrame*)> frame(av_frame_alloc(),
                                                     [](AVFrame* f) { av_frame_free(&f); });
  std::unique_ptr<AVPacket, void (*)(AVPacket*)> pkt(av_packet_alloc(),
                                                     [](AVPacket* p) { av_packet_free(&p); });
  SwsContext* sws = nullptr;
  auto receive = [&] {
    for (;;) {
      const int ret = avcodec_receive_frame(dec.get(), frame.get());
      if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return;
      check(ret, "decode");
      RgbImage img;
      img.width = frame->width;
      img.height = frame->height;
      img.rgb.resize(static_cast<size_t>(img.width) * img.height * 3);
      sws = sws_getCachedContext(
          sws, frame->width, frame->height, static_cast<AVPixelFormat>(frame->format), frame->width,
          frame->height, AV_PIX_FMT_RGB24, SWS_BILINEAR, nullptr, nullptr, nullptr);
      uint8_t* dst[1] = {img.rgb.data()};
      const int dst_stride[1] = {img.width * 3};
      sws_scale(sws, frame->data, frame->linesize, 0, frame->height, dst, dst_stride);
      const int64_t ts = frame->best_effort_timestamp;
      out.pts.push_back(ts == AV_NOPTS_VALUE ? -1 : ts * av_q2d(st->time_base));
      out.frames.push_back(std::move(img));
    }
  };
  while (av_read_frame(fmt.get(), pkt.get()) >= 0) {
    if (pkt->stream_index == si) check(avcodec_send_packet(dec.get(), pkt.get()), "send");
    av_packet_unref(pkt.get());
    receive();
  }
  check(avcodec_send_packet(dec.get(), nullptr), "flush");
  receive();
  sws_freeContext(sws);
  return out;
}

double mean_abs_diff(const RgbImage& a, const RgbImage& b) {
  if (a.rgb.size() != b.rgb.size()) throw std::runtime_error("sizes differ");
  double sum = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return sum / static_cast<double>(a.rgb.size());
}

double variance(const RgbImage& img) {
  const size_t n = img.rgb.size() / 3;
  double s = 0, s2 = 0;
  for (size_t i = 0; i < n; ++i) {
    const double v = (img.rgb[3 * i] + img.rgb[3 * i + 1] + img.rgb[3 * i + 2]) / 3.0;
    s += v;
    s2 += v * v;
  }
  const double m = s / n;
  return s2 / n - m * m;
}

}  // namespace phrisim::test
