#include "render/mp4_encoder.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <dlfcn.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>

#include "common/atomic_file.h"
#include "common/error.h"
#include "render/video_spec.h"

namespace phrisim {
namespace {

// libav is loaded with dlopen on the first video or snapshot, not linked: libavcodec pulls in
// ~130 shared libraries (every codec's and their dependencies), whose loading, relocation and
// static initialisers cost ~0.1 s of CPU at the start of every phrisim process, video or not
// (a fifth of the CPU of the 57-point Fig. 4 batch). The headers still give the types.
#define PHRISIM_LIBAV_FUNCTIONS(X)            \
  X(avutil, av_d2q)                           \
  X(avutil, av_dict_free)                     \
  X(avutil, av_dict_set)                      \
  X(avutil, av_frame_alloc)                   \
  X(avutil, av_frame_free)                    \
  X(avutil, av_frame_get_buffer)              \
  X(avutil, av_frame_make_writable)           \
  X(avutil, av_free)                          \
  X(avutil, av_freep)                         \
  X(avutil, av_image_copy_plane)              \
  X(avutil, av_log_get_level)                 \
  X(avutil, av_log_set_level)                 \
  X(avutil, av_malloc)                        \
  X(avutil, av_opt_set)                       \
  X(avutil, av_rescale_q)                     \
  X(avutil, av_strerror)                      \
  X(avcodec, av_packet_alloc)                 \
  X(avcodec, av_packet_free)                  \
  X(avcodec, av_packet_rescale_ts)            \
  X(avcodec, av_packet_unref)                 \
  X(avcodec, avcodec_alloc_context3)          \
  X(avcodec, avcodec_find_encoder)            \
  X(avcodec, avcodec_find_encoder_by_name)    \
  X(avcodec, avcodec_free_context)            \
  X(avcodec, avcodec_open2)                   \
  X(avcodec, avcodec_parameters_from_context) \
  X(avcodec, avcodec_receive_packet)          \
  X(avcodec, avcodec_send_frame)              \
  X(avformat, av_interleaved_write_frame)     \
  X(avformat, av_write_trailer)               \
  X(avformat, avformat_alloc_output_context2) \
  X(avformat, avformat_free_context)          \
  X(avformat, avformat_new_stream)            \
  X(avformat, avformat_write_header)          \
  X(avformat, avio_alloc_context)             \
  X(avformat, avio_context_free)              \
  X(avformat, avio_flush)                     \
  X(swscale, sws_freeContext)                 \
  X(swscale, sws_getContext)                  \
  X(swscale, sws_scale)

struct LibavApi {
#define PHRISIM_LIBAV_MEMBER(lib, f) decltype(&::f) f = nullptr;
  PHRISIM_LIBAV_FUNCTIONS(PHRISIM_LIBAV_MEMBER)
#undef PHRISIM_LIBAV_MEMBER
};

#define PHRISIM_STR(x) PHRISIM_STR2(x)
#define PHRISIM_STR2(x) #x
enum LibavLib { avutil, avcodec, avformat, swscale };
// lib<name>.so.<major>, the major the headers are of (the ABI compiled against), and its
// Debian package.
constexpr const char* kSonames[] = {"libavutil.so." PHRISIM_STR(LIBAVUTIL_VERSION_MAJOR),
                                    "libavcodec.so." PHRISIM_STR(LIBAVCODEC_VERSION_MAJOR),
                                    "libavformat.so." PHRISIM_STR(LIBAVFORMAT_VERSION_MAJOR),
                                    "libswscale.so." PHRISIM_STR(LIBSWSCALE_VERSION_MAJOR)};
constexpr const char* kPackages[] = {"libavutil" PHRISIM_STR(LIBAVUTIL_VERSION_MAJOR),
                                     "libavcodec" PHRISIM_STR(LIBAVCODEC_VERSION_MAJOR),
                                     "libavformat" PHRISIM_STR(LIBAVFORMAT_VERSION_MAJOR),
                                     "libswscale" PHRISIM_STR(LIBSWSCALE_VERSION_MAJOR)};

template <class F>
void resolve(void* lib, F& f, const char* soname, const char* name) {
  f = reinterpret_cast<F>(dlsym(lib, name));
  if (!f) throw RunError(std::string("video: ") + soname + " has no " + name);
}

LibavApi load_libav() {
  void* handles[4] = {};
  for (int i = 0; i < 4; ++i) {
    // Never unloaded: encoders may keep threads and callbacks until the process ends.
    handles[i] = dlopen(kSonames[i], RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (!handles[i]) {
      const char* e = dlerror();
      throw RunError(std::string("video: cannot load ") + kSonames[i] +
                     " (Debian: " + kPackages[i] + "): " + (e ? e : "dlopen failed"));
    }
  }
  LibavApi api;
#define PHRISIM_LIBAV_RESOLVE(lib, f) resolve(handles[lib], api.f, kSonames[lib], #f);
  PHRISIM_LIBAV_FUNCTIONS(PHRISIM_LIBAV_RESOLVE)
#undef PHRISIM_LIBAV_RESOLVE
  return api;
}

const LibavApi& lav() {
  static const LibavApi api = load_libav();  // thread-safe, once (retried if it threw)
  return api;
}

}  // namespace

std::string av_error_string(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = "";
  lav().av_strerror(code, buf, sizeof buf);
  return buf;
}

namespace {

struct CodecCtxDeleter {
  void operator()(AVCodecContext* c) const { lav().avcodec_free_context(&c); }
};
struct FrameDeleter {
  void operator()(AVFrame* f) const { lav().av_frame_free(&f); }
};
struct PacketDeleter {
  void operator()(AVPacket* p) const { lav().av_packet_free(&p); }
};
struct SwsDeleter {
  void operator()(SwsContext* s) const { lav().sws_freeContext(s); }
};
// The output context and its AVIO on our own file descriptor: freed together (the descriptor
// belongs to the AtomicFile).
struct FormatCtxDeleter {
  void operator()(AVFormatContext* f) const {
    if (f->pb) {
      lav().av_freep(&f->pb->buffer);
      lav().avio_context_free(&f->pb);
    }
    lav().avformat_free_context(f);
  }
};

// AVIO callbacks on the AtomicFile's descriptor: libavformat never opens the output by name, so
// it can neither follow a symlink nor replace a device node (the faststart pass only reads the
// temporary back).
int fd_write(void* opaque, uint8_t* buf, int size) {
  const int fd = *static_cast<int*>(opaque);
  int done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, buf + done, static_cast<size_t>(size - done));
    if (n < 0) {
      if (errno == EINTR) continue;
      return AVERROR(errno);
    }
    done += static_cast<int>(n);
  }
  return size;
}

int64_t fd_seek(void* opaque, int64_t offset, int whence) {
  const int fd = *static_cast<int*>(opaque);
  if (whence & AVSEEK_SIZE) {
    const off_t here = ::lseek(fd, 0, SEEK_CUR);
    const off_t end = ::lseek(fd, 0, SEEK_END);
    ::lseek(fd, here, SEEK_SET);
    return end < 0 ? AVERROR(errno) : end;
  }
  const off_t r = ::lseek(fd, offset, whence & ~AVSEEK_FORCE);
  return r < 0 ? AVERROR(errno) : r;
}
using CodecCtx = std::unique_ptr<AVCodecContext, CodecCtxDeleter>;
using Frame = std::unique_ptr<AVFrame, FrameDeleter>;
using Packet = std::unique_ptr<AVPacket, PacketDeleter>;

void check(int ret, const std::string& what) {
  if (ret < 0) throw RunError("video: " + what + ": " + av_error_string(ret));
}

// H.264 first (libx264 by name, so a hardware-only H.264 wrapper is not picked first), then
// MPEG-4 Part 2, which every libavcodec build has.
const AVCodec* find_video_encoder() {
  if (const AVCodec* c = lav().avcodec_find_encoder_by_name("libx264")) return c;
  if (const AVCodec* c = lav().avcodec_find_encoder(AV_CODEC_ID_H264)) return c;
  return lav().avcodec_find_encoder(AV_CODEC_ID_MPEG4);
}

}  // namespace

struct Mp4Encoder::Impl {
  std::filesystem::path path;
  EncoderSettings settings;
  AtomicFile file;  // the MP4 under construction; renamed onto `path` by finish()
  int fd = -1;      // file.fd(), the AVIO callbacks' opaque
  std::unique_ptr<AVFormatContext, FormatCtxDeleter> fmt;
  CodecCtx enc;
  AVStream* stream = nullptr;  // owned by fmt
  Frame frame;
  Packet packet;
  std::unique_ptr<SwsContext, SwsDeleter> sws;
  std::string codec_name;
  int64_t next_pts = 0;
  bool finished = false;

  Impl(const std::filesystem::path& p, const EncoderSettings& s)
      : path(p), settings(s), file((check_settings(s), p)), fd(file.fd()) {
    // libav's default level prints x264's statistics on every run; keep a caller's choice.
    if (lav().av_log_get_level() == AV_LOG_INFO) lav().av_log_set_level(AV_LOG_ERROR);
    AVFormatContext* f = nullptr;
    check(lav().avformat_alloc_output_context2(&f, nullptr, "mp4", file.temp_path().c_str()),
          "cannot make an MP4 muxer for " + path.string());
    fmt.reset(f);
    open_encoder(s);
    open_output();
    make_frames(s);
  }

  static void check_settings(const EncoderSettings& s) {
    throw_problems("video", check_frame_size(s.width, s.height));
    throw_problems("video", check_fps(s.fps));
  }

  void open_encoder(const EncoderSettings& s) {
    const AVCodec* codec = s.codec.empty() ? find_video_encoder()
                                           : lav().avcodec_find_encoder_by_name(s.codec.c_str());
    if (!codec) {
      throw RunError(s.codec.empty()
                         ? "video: libavcodec has neither an H.264 nor an MPEG-4 encoder"
                         : "video: libavcodec has no encoder " + s.codec);
    }
    codec_name = codec->name;
    enc.reset(lav().avcodec_alloc_context3(codec));
    if (!enc) throw RunError("video: avcodec_alloc_context3 failed");
    const AVRational rate = lav().av_d2q(s.fps, 1 << 16);
    enc->width = s.width;
    enc->height = s.height;
    enc->pix_fmt = AV_PIX_FMT_YUV420P;
    enc->framerate = rate;
    enc->time_base = av_inv_q(rate);  // one tick per frame
    enc->gop_size = std::max(1, static_cast<int>(std::lround(2 * s.fps)));
    enc->thread_count = 0;  // the encoder's own choice
    if (codec->id == AV_CODEC_ID_H264) {
      const char* preset = s.quality == "high"   ? "medium"
                           : s.quality == "fast" ? "ultrafast"
                                                 : "veryfast";
      lav().av_opt_set(enc->priv_data, "preset", preset, 0);
      lav().av_opt_set(enc->priv_data, "crf", s.quality == "high" ? "18" : "23", 0);
    } else {
      enc->flags |= AV_CODEC_FLAG_QSCALE;
      enc->global_quality = FF_QP2LAMBDA * (s.quality == "high" ? 2 : 4);
    }
    if (fmt->oformat->flags & AVFMT_GLOBALHEADER) enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    check(lav().avcodec_open2(enc.get(), codec, nullptr), "cannot open encoder " + codec_name);

    stream = lav().avformat_new_stream(fmt.get(), nullptr);
    if (!stream) throw RunError("video: avformat_new_stream failed");
    stream->time_base = enc->time_base;
    stream->avg_frame_rate = rate;
    check(lav().avcodec_parameters_from_context(stream->codecpar, enc.get()),
          "avcodec_parameters_from_context");
  }

  void open_output() {
    constexpr int kBufferBytes = 1 << 16;
    auto* buffer = static_cast<unsigned char*>(lav().av_malloc(kBufferBytes));
    if (!buffer) throw RunError("video: out of memory");
    fmt->pb = lav().avio_alloc_context(buffer, kBufferBytes, 1, &fd, nullptr, fd_write, fd_seek);
    if (!fmt->pb) {
      lav().av_free(buffer);
      throw RunError("video: out of memory");
    }
    fmt->flags |= AVFMT_FLAG_CUSTOM_IO;
    AVDictionary* opts = nullptr;
    lav().av_dict_set(&opts, "movflags", "+faststart", 0);  // index first: plays while downloading
    const int ret = lav().avformat_write_header(fmt.get(), &opts);
    lav().av_dict_free(&opts);
    check(ret, "cannot write the MP4 header of " + path.string());
  }

  void make_frames(const EncoderSettings& s) {
    frame.reset(lav().av_frame_alloc());
    packet.reset(lav().av_packet_alloc());
    if (!frame || !packet) throw RunError("video: out of memory");
    frame->format = AV_PIX_FMT_YUV420P;
    frame->width = s.width;
    frame->height = s.height;
    check(lav().av_frame_get_buffer(frame.get(), 0), "av_frame_get_buffer");
    sws.reset(lav().sws_getContext(s.width, s.height, AV_PIX_FMT_RGB24, s.width, s.height,
                                   AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr));
    if (!sws) throw RunError("video: sws_getContext failed");
  }

  // Moves every packet the encoder has ready into the file.
  void drain() {
    for (;;) {
      const int ret = lav().avcodec_receive_packet(enc.get(), packet.get());
      if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return;
      check(ret, "encoding with " + codec_name);
      lav().av_packet_rescale_ts(packet.get(), enc->time_base, stream->time_base);
      packet->duration = lav().av_rescale_q(1, enc->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check(lav().av_interleaved_write_frame(fmt.get(), packet.get()), "writing " + path.string());
    }
  }

  void encode(const uint8_t* rgb) {
    if (finished) throw RunError("video: frame after finish()");
    check(lav().av_frame_make_writable(frame.get()), "av_frame_make_writable");
    const uint8_t* src[1] = {rgb};
    const int src_stride[1] = {settings.width * 3};
    lav().sws_scale(sws.get(), src, src_stride, 0, settings.height, frame->data, frame->linesize);
    frame->pts = next_pts++;
    check(lav().avcodec_send_frame(enc.get(), frame.get()), "encoding with " + codec_name);
    drain();
  }

  void finish() {
    if (finished) return;
    finished = true;
    check(lav().avcodec_send_frame(enc.get(), nullptr), "flushing " + codec_name);
    drain();
    check(lav().av_write_trailer(fmt.get()), "writing the MP4 index of " + path.string());
    lav().avio_flush(fmt->pb);
    check(fmt->pb->error, "writing " + path.string());
    file.commit();  // closes, checks the target once more and renames the temporary onto it
  }
};

Mp4Encoder::Mp4Encoder(const std::filesystem::path& path, const EncoderSettings& settings)
    : impl_(std::make_unique<Impl>(path, settings)) {}
Mp4Encoder::~Mp4Encoder() = default;
void Mp4Encoder::encode(const uint8_t* rgb) { impl_->encode(rgb); }
void Mp4Encoder::finish() { impl_->finish(); }
const std::string& Mp4Encoder::codec_name() const { return impl_->codec_name; }
int64_t Mp4Encoder::frames() const { return impl_->next_pts; }

void write_png(const std::filesystem::path& path, const uint8_t* rgb, int width, int height) {
  const AVCodec* codec = lav().avcodec_find_encoder(AV_CODEC_ID_PNG);
  if (!codec) throw RunError("snapshot: libavcodec has no PNG encoder");
  CodecCtx ctx(lav().avcodec_alloc_context3(codec));
  if (!ctx) throw RunError("snapshot: avcodec_alloc_context3 failed");
  ctx->width = width;
  ctx->height = height;
  ctx->pix_fmt = AV_PIX_FMT_RGB24;
  ctx->time_base = AVRational{1, 1};
  check(lav().avcodec_open2(ctx.get(), codec, nullptr), "snapshot: cannot open the PNG encoder");
  Frame frame(lav().av_frame_alloc());
  Packet packet(lav().av_packet_alloc());
  if (!frame || !packet) throw RunError("snapshot: out of memory");
  frame->format = AV_PIX_FMT_RGB24;
  frame->width = width;
  frame->height = height;
  check(lav().av_frame_get_buffer(frame.get(), 0), "snapshot: av_frame_get_buffer");
  lav().av_image_copy_plane(frame->data[0], frame->linesize[0], rgb, width * 3, width * 3, height);
  frame->pts = 0;
  check(lav().avcodec_send_frame(ctx.get(), frame.get()), "snapshot: PNG encoding");
  check(lav().avcodec_send_frame(ctx.get(), nullptr), "snapshot: PNG encoding");
  // Through an AtomicFile: no half-written PNG under the name, no symlink followed.
  AtomicFile out(path);
  for (;;) {
    const int ret = lav().avcodec_receive_packet(ctx.get(), packet.get());
    if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) break;
    check(ret, "snapshot: PNG encoding");
    out.write(std::string_view(reinterpret_cast<const char*>(packet->data),
                               static_cast<size_t>(packet->size)));
    lav().av_packet_unref(packet.get());
  }
  out.commit();
}

}  // namespace phrisim
