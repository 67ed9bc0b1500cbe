// Encoding through FFmpeg's libraries directly rather than cv::VideoWriter: OpenCV 4.6 opens libx264
// with its default "medium" preset and passes no encoder options (OPENCV_FFMPEG_WRITER_OPTIONS only
// selects hardware acceleration there), which costs more per frame than rendering does.
#include "viz/video.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/output_ownership.h"

namespace ferry::viz {
namespace {

std::string av_error_text(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof(text));
  return text;
}

std::uint32_t fourcc_tag(const std::string& fourcc) {
  return MKTAG(fourcc[0], fourcc[1], fourcc[2], fourcc[3]);
}

// RGB → limited-range BT.601 YUV 4:2:0 (ITU-R BT.601: Y in 16…235, Cb and Cr in 16…240), each chroma
// sample from the mean of its 2 × 2 pixels: the matrix and range swscale uses for this pair of
// formats, with a box filter for chroma, in a fraction of swscale's time for the one conversion the
// default video needs (docs/figures.md). Coefficients in 16-bit fixed point, rounded; the picture's
// width and height are even (VideoFile checks them).
void rgb_to_yuv420(const Image& rgb, AVFrame* yuv) {
  constexpr int kYr = 16829, kYg = 33039, kYb = 6416;      // 0.256788, 0.504129, 0.097906 × 65536
  constexpr int kUr = -9714, kUg = -19070, kUb = 28784;    // −0.148223, −0.290993, 0.439216
  constexpr int kVr = 28784, kVg = -24103, kVb = -4681;    // 0.439216, −0.367788, −0.071427
  constexpr int kHalf = 1 << 15;
  const int w = rgb.width, h = rgb.height;
  for (int y = 0; y < h; y += 2) {
    const std::uint8_t* top = rgb.rgb.data() + static_cast<std::size_t>(y) * w * 3;
    const std::uint8_t* bottom = top + static_cast<std::size_t>(w) * 3;
    std::uint8_t* y_top = yuv->data[0] + static_cast<std::ptrdiff_t>(y) * yuv->linesize[0];
    std::uint8_t* y_bottom = y_top + yuv->linesize[0];
    std::uint8_t* u = yuv->data[1] + static_cast<std::ptrdiff_t>(y / 2) * yuv->linesize[1];
    std::uint8_t* v = yuv->data[2] + static_cast<std::ptrdiff_t>(y / 2) * yuv->linesize[2];
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* a = top + 3 * x;
      const std::uint8_t* b = bottom + 3 * x;
      y_top[x] = static_cast<std::uint8_t>(16 + ((kYr * a[0] + kYg * a[1] + kYb * a[2] + kHalf) >> 16));
      y_bottom[x] = static_cast<std::uint8_t>(16 + ((kYr * b[0] + kYg * b[1] + kYb * b[2] + kHalf) >> 16));
    }
    for (int x = 0; x < w; x += 2) {
      const std::uint8_t* a = top + 3 * x;
      const std::uint8_t* b = bottom + 3 * x;
      // Sums of four pixels: the mean's conversion is the sum's, divided by 4 (two more bits).
      const int r = a[0] + a[3] + b[0] + b[3], g = a[1] + a[4] + b[1] + b[4], bl = a[2] + a[5] + b[2] + b[5];
      u[x / 2] = static_cast<std::uint8_t>(128 + ((kUr * r + kUg * g + kUb * bl + (kHalf << 2)) >> 18));
      v[x / 2] = static_cast<std::uint8_t>(128 + ((kVr * r + kVg * g + kVb * bl + (kHalf << 2)) >> 18));
    }
  }
}

}  // namespace

struct VideoFile::Impl {
  AtomicOutputPath output;
  int width, height;
  int frames = 0;
  std::string codec, encoder_name;
  AVFormatContext* format = nullptr;
  AVCodecContext* encoder = nullptr;
  AVStream* stream = nullptr;
  AVFrame* picture = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* rgb_to_yuv = nullptr;

  Impl(const std::filesystem::path& path, int w, int h) : output(path), width(w), height(h) {}

  ~Impl() { close(); }

  void close() {
    sws_freeContext(rgb_to_yuv);
    rgb_to_yuv = nullptr;
    av_packet_free(&packet);
    av_frame_free(&picture);
    avcodec_free_context(&encoder);
    if (format != nullptr) {
      avio_closep(&format->pb);
      avformat_free_context(format);
      format = nullptr;
    }
  }

  // The encoder for a FourCC in this container: H.264 prefers libx264 (the one whose speed settings
  // are known); anything else is what the container maps the tag to (mp4v → MPEG-4 Part 2, MJPG → MJPEG).
  const AVCodec* find_encoder(const std::string& fourcc) const {
    if (fourcc == "avc1" || fourcc == "h264" || fourcc == "H264") {
      if (const AVCodec* x264 = avcodec_find_encoder_by_name("libx264")) return x264;
      return avcodec_find_encoder(AV_CODEC_ID_H264);
    }
    // The MP4 muxer's own table holds object type numbers, not FourCCs: look in QuickTime's and AVI's too.
    const AVCodecTag* const known_tags[] = {avformat_get_mov_video_tags(), avformat_get_riff_video_tags(), nullptr};
    AVCodecID id = av_codec_get_id(format->oformat->codec_tag, fourcc_tag(fourcc));
    if (id == AV_CODEC_ID_NONE) id = av_codec_get_id(known_tags, fourcc_tag(fourcc));
    return id == AV_CODEC_ID_NONE ? nullptr : avcodec_find_encoder(id);
  }

  // libx264's settings for the default video: "ultrafast" (no B-frames, CAVLC, the simplest motion
  // search) takes 40 % less wall time than "veryfast" for a 900-frame run video and is closer to what
  // was drawn (worst frame 39.7 dB against 38.7 dB at the same CRF), for files about 3 times larger
  // (1.3 MB for 30 s of a 3-agent run): drawn content (flat colours, mostly static, small moving bodies)
  // needs no more (docs/figures.md). CRF 20 keeps text and thin lines crisp.
  static void configure_x264(AVCodecContext* context) {
    av_opt_set(context->priv_data, "preset", "ultrafast", 0);
    av_opt_set(context->priv_data, "crf", "20", 0);
  }

  // Other encoders: a fixed quantiser (2 = best … 31 = worst) instead of a guessed bit rate.
  static void configure_quantiser(AVCodecContext* context) {
    context->flags |= AV_CODEC_FLAG_QSCALE;
    context->global_quality = FF_QP2LAMBDA * 3;
  }

  bool open(const std::string& fourcc, double fps) {
    close();
    const std::string file = output.temporary().string();
    if (avformat_alloc_output_context2(&format, nullptr, nullptr, file.c_str()) < 0 || format == nullptr) return false;
    const AVCodec* codec_found = find_encoder(fourcc);
    if (codec_found == nullptr || avformat_query_codec(format->oformat, codec_found->id, FF_COMPLIANCE_NORMAL) != 1) {
      close();
      return false;
    }
    encoder = avcodec_alloc_context3(codec_found);
    encoder->width = width;
    encoder->height = height;
    const AVRational frame_rate = av_d2q(fps, 100000);
    encoder->time_base = av_inv_q(frame_rate);
    encoder->framerate = frame_rate;
    // The encoder's first choice: 4:2:0 for libx264 and MPEG-4, full-range 4:2:0 for MJPEG.
    encoder->pix_fmt = codec_found->pix_fmts != nullptr ? codec_found->pix_fmts[0] : AV_PIX_FMT_YUV420P;
    // swscale converts with the BT.601 matrix; saying so keeps players from assuming BT.709 for HD.
    encoder->colorspace = AVCOL_SPC_SMPTE170M;
    encoder->color_primaries = AVCOL_PRI_SMPTE170M;
    encoder->color_trc = AVCOL_TRC_SMPTE170M;
    encoder->thread_count = 0;  // as many as the encoder sees fit for the machine's cores
    if (format->oformat->flags & AVFMT_GLOBALHEADER) encoder->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if (codec_found->id == AV_CODEC_ID_H264 && std::string(codec_found->name) == "libx264") configure_x264(encoder);
    else configure_quantiser(encoder);
    if (avcodec_open2(encoder, codec_found, nullptr) < 0) {
      close();
      return false;
    }
    stream = avformat_new_stream(format, nullptr);
    avcodec_parameters_from_context(stream->codecpar, encoder);
    stream->time_base = encoder->time_base;
    stream->avg_frame_rate = frame_rate;

    picture = av_frame_alloc();
    picture->format = encoder->pix_fmt;
    picture->width = width;
    picture->height = height;
    packet = av_packet_alloc();
    rgb_to_yuv = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, encoder->pix_fmt, SWS_BILINEAR,
                                nullptr, nullptr, nullptr);
    if (av_frame_get_buffer(picture, 0) < 0 || packet == nullptr || rgb_to_yuv == nullptr ||
        avio_open(&format->pb, file.c_str(), AVIO_FLAG_WRITE) < 0) {
      close();
      return false;
    }
    // The mark that lets a later run replace this file (common/output_ownership.h).
    av_dict_set(&format->metadata, "comment", kWrittenByFerry, 0);
    // The index at the front, so that browsers can start playing before the whole file has arrived.
    AVDictionary* muxer_options = nullptr;
    av_dict_set(&muxer_options, "movflags", "+faststart", 0);
    const int written = avformat_write_header(format, &muxer_options);
    av_dict_free(&muxer_options);
    if (written < 0) {
      close();
      return false;
    }
    codec = fourcc;
    encoder_name = codec_found->name;
    return true;
  }

  // Sends one picture (nullptr: end of stream) and writes every packet the encoder has ready.
  void encode(const AVFrame* frame) {
    int status = avcodec_send_frame(encoder, frame);
    if (status < 0) throw InputError(output.target().string() + ": video encoding failed (" + av_error_text(status) + ")");
    while ((status = avcodec_receive_packet(encoder, packet)) == 0) {
      av_packet_rescale_ts(packet, encoder->time_base, stream->time_base);
      packet->stream_index = stream->index;
      status = av_interleaved_write_frame(format, packet);
      if (status < 0) throw InputError(output.target().string() + ": writing the video failed (" + av_error_text(status) + ")");
    }
    if (status != AVERROR(EAGAIN) && status != AVERROR_EOF) {
      throw InputError(output.target().string() + ": video encoding failed (" + av_error_text(status) + ")");
    }
  }
};

VideoFile::VideoFile(const std::filesystem::path& path, int width, int height, double fps, const std::string& codec) {
  require_input(fps > 0 && fps <= 240, path.string() + ": fps must be in (0, 240] (got " + full_precision(fps) + ")");
  require_input(codec.size() == 4, path.string() + ": codec must be a four-character code (got '" + codec + "')");
  // 4:2:0 chroma needs even sizes.
  require_input(width % 2 == 0 && height % 2 == 0 && width > 0 && height > 0,
                path.string() + ": video frames need an even width and height (got " + std::to_string(width) + "x" +
                    std::to_string(height) + ")");
  // FFmpeg's encoders report their settings and statistics at the "info" level on stderr.
  av_log_set_level(AV_LOG_ERROR);
  impl_ = std::make_unique<Impl>(path, width, height);
  const bool opened = impl_->open(codec, fps) || (codec == "avc1" && impl_->open("mp4v", fps));
  require_input(opened, path.string() + ": no video encoder for codec '" + codec + "' in this container (FFmpeg)");
}

VideoFile::~VideoFile() = default;

void VideoFile::add(const Image& frame) {
  Impl& v = *impl_;
  FERRY_CHECK(frame.width == v.width && frame.height == v.height && v.encoder != nullptr);
  FERRY_CHECK(av_frame_make_writable(v.picture) >= 0);
  if (v.encoder->pix_fmt == AV_PIX_FMT_YUV420P) {
    rgb_to_yuv420(frame, v.picture);
  } else {
    const std::uint8_t* rows[] = {frame.rgb.data()};
    const int strides[] = {3 * frame.width};
    sws_scale(v.rgb_to_yuv, rows, strides, 0, frame.height, v.picture->data, v.picture->linesize);
  }
  v.picture->pts = v.frames;
  v.encode(v.picture);
  ++v.frames;
}

void VideoFile::finish() {
  Impl& v = *impl_;
  FERRY_CHECK(v.encoder != nullptr);
  v.encode(nullptr);
  const int status = av_write_trailer(v.format);
  if (status < 0) throw InputError(v.output.target().string() + ": finishing the video failed (" + av_error_text(status) + ")");
  v.close();
  v.output.commit();
}

const std::string& VideoFile::codec() const { return impl_->codec; }
const std::string& VideoFile::encoder() const { return impl_->encoder_name; }
int VideoFile::frames() const { return impl_->frames; }

}  // namespace ferry::viz
