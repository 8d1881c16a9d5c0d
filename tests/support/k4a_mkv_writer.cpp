#include "k4a_mkv_writer.hpp"

extern "C" {
#include <libavformat/avformat.h>
#include <libavutil/mem.h>
}

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace sonopath::test {

namespace {

void check(int rc, const char* what) {
  if (rc < 0)
    throw std::runtime_error(std::string("writeK4aMkv: ") + what + " failed (" + std::to_string(rc) + ")");
}

// FFmpeg's muxer stores raw video as bottom-up 24-bit RGB (BITMAPINFOHEADER height −h, 24 bpp, BI_RGB);
// k4arecorder's header says 16-bit b16g. Same-size fields, patched in place to what k4arecorder writes.
void patchBitmapHeader(const std::string& path, int height) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto codec = bytes.find("V_MS/VFW/FOURCC");
  const auto priv = bytes.find("\x63\xa2\xa8", codec);  // CodecPrivate, 40 bytes
  if (codec == std::string::npos || priv == std::string::npos)
    throw std::runtime_error("writeK4aMkv: no BITMAPINFOHEADER in " + path);
  const auto bih = priv + 3;
  const auto put = [&](std::size_t at, std::uint32_t value, int n) {
    for (int i = 0; i < n; ++i)
      bytes[at + i] = static_cast<char>((value >> (8 * i)) & 0xff);  // little-endian
  };
  put(bih + 8, static_cast<std::uint32_t>(height), 4);  // biHeight: top-down
  put(bih + 14, 16, 2);                                 // biBitCount
  put(bih + 16, MKTAG('b', '1', '6', 'g'), 4);          // biCompression
  f.seekp(0);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

void writeK4aMkv(const std::string& path, const K4aMkvContent& c) {
  AVFormatContext* ctx = nullptr;
  check(avformat_alloc_output_context2(&ctx, nullptr, "matroska", path.c_str()), "alloc");
  struct Closer {
    AVFormatContext* ctx;
    ~Closer() {
      if (ctx->pb) avio_closep(&ctx->pb);
      avformat_free_context(ctx);
    }
  } closer{ctx};
  const auto start_us = c.timestamps_usec.empty() ? 0 : c.timestamps_usec.front();
  av_dict_set(&ctx->metadata, "title", "Azure Kinect", 0);
  av_dict_set(&ctx->metadata, "K4A_START_OFFSET_NS", std::to_string(start_us * 1000).c_str(), 0);

  AVStream* depth = avformat_new_stream(ctx, nullptr);
  depth->codecpar->codec_type = AVMEDIA_TYPE_VIDEO;
  depth->codecpar->codec_id = AV_CODEC_ID_RAWVIDEO;
  depth->codecpar->width = c.depth_mm.empty() ? 640 : c.depth_mm.front().cols;
  depth->codecpar->height = c.depth_mm.empty() ? 576 : c.depth_mm.front().rows;
  depth->time_base = AVRational{1, 1000000};
  av_dict_set(&depth->metadata, "title", "DEPTH", 0);
  av_dict_set(&depth->metadata, "K4A_DEPTH_MODE", c.depth_mode.c_str(), 0);

  AVStream* colour = nullptr;
  if (!c.colour_jpeg.empty()) {
    colour = avformat_new_stream(ctx, nullptr);
    colour->codecpar->codec_type = AVMEDIA_TYPE_VIDEO;
    colour->codecpar->codec_id = AV_CODEC_ID_MJPEG;
    colour->codecpar->width = 1280;
    colour->codecpar->height = 720;
    colour->time_base = AVRational{1, 1000000};
    av_dict_set(&colour->metadata, "title", "COLOR", 0);
    av_dict_set(&colour->metadata, "K4A_COLOR_MODE", c.colour_mode.c_str(), 0);
  }

  AVStream* att = avformat_new_stream(ctx, nullptr);
  att->codecpar->codec_type = AVMEDIA_TYPE_ATTACHMENT;
  att->codecpar->extradata = static_cast<std::uint8_t*>(av_mallocz(c.calibration_json.size() + 1 + 64));
  std::memcpy(att->codecpar->extradata, c.calibration_json.data(), c.calibration_json.size());
  att->codecpar->extradata_size = static_cast<int>(c.calibration_json.size() + 1);  // with the SDK's NUL
  av_dict_set(&att->metadata, "filename", "calibration.json", 0);
  av_dict_set(&att->metadata, "mimetype", "application/octet-stream", 0);

  check(avio_open(&ctx->pb, path.c_str(), AVIO_FLAG_WRITE), "open");
  AVDictionary* options = nullptr;
  av_dict_set(&options, "allow_raw_vfw", "1", 0);  // V_MS/VFW/FOURCC with b16g, as k4arecorder writes it
  const int rc = avformat_write_header(ctx, &options);
  av_dict_free(&options);
  check(rc, "header");
  AVPacket* pkt = av_packet_alloc();
  for (std::size_t i = 0; i < c.depth_mm.size(); ++i) {
    const cv::Mat& d = c.depth_mm[i];
    check(av_new_packet(pkt, static_cast<int>(d.total() * 2)), "packet");
    for (int v = 0; v < d.rows; ++v)
      for (int u = 0; u < d.cols; ++u) {
        const auto x = d.at<std::uint16_t>(v, u);
        std::uint8_t* out = pkt->data + 2 * (static_cast<std::size_t>(v) * d.cols + u);
        out[0] = static_cast<std::uint8_t>(x >> 8);  // big-endian, as the SDK writes it
        out[1] = static_cast<std::uint8_t>(x & 0xff);
      }
    pkt->stream_index = depth->index;
    pkt->pts = pkt->dts =
        av_rescale_q(c.timestamps_usec[i] - start_us, AVRational{1, 1000000}, depth->time_base);
    pkt->duration = i + 1 < c.depth_mm.size() ? av_rescale_q(c.timestamps_usec[i + 1] - c.timestamps_usec[i],
                                                             AVRational{1, 1000000}, depth->time_base)
                                              : 0;
    pkt->flags |= AV_PKT_FLAG_KEY;
    const std::int64_t pts_us = c.timestamps_usec[i] - start_us;
    int rc = av_interleaved_write_frame(ctx, pkt);
    if (rc >= 0 && colour && i < c.colour_jpeg.size() && !c.colour_jpeg[i].empty()) {
      const auto& jpeg = c.colour_jpeg[i];
      rc = av_new_packet(pkt, static_cast<int>(jpeg.size()));
      if (rc >= 0) {
        std::memcpy(pkt->data, jpeg.data(), jpeg.size());
        pkt->stream_index = colour->index;
        pkt->pts = pkt->dts = av_rescale_q(pts_us, AVRational{1, 1000000}, colour->time_base);
        pkt->flags |= AV_PKT_FLAG_KEY;
        rc = av_interleaved_write_frame(ctx, pkt);
      }
    }
    if (rc < 0) av_packet_free(&pkt);
    check(rc, "write");
  }
  av_packet_free(&pkt);
  check(av_write_trailer(ctx), "trailer");
  avio_closep(&ctx->pb);
  patchBitmapHeader(path, depth->codecpar->height);
}

}  // namespace sonopath::test
