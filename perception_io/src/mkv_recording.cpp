#include "mkv_recording.hpp"

extern "C" {
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
}

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sonopath/core/error.hpp"
#include "sonopath/perception_io/body_tracking_json.hpp"
#include "sonopath/perception_io/calibration_json.hpp"
#include "sonopath/perception_io/recording_yaml.hpp"

namespace sonopath::perception {

namespace {

// Depth and body-tracking timestamps of one capture are the same device clock; allow for rounding only.
constexpr std::int64_t kBodyMatchTolerance_us = 1000;

std::string avError(int rc) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(rc, text, sizeof text);
  return text;
}

std::optional<std::string> tag(const AVDictionary* dict, const char* key) {
  if (const AVDictionaryEntry* e = av_dict_get(dict, key, nullptr, 0)) return std::string(e->value);
  return std::nullopt;
}

std::string fourcc(std::uint32_t tag) {
  std::string s;
  for (int i = 0; i < 4; ++i, tag >>= 8) {
    const auto c = static_cast<char>(tag & 0xff);
    s += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  }
  return s;
}

// Index of the element of `sorted` (increasing in key) whose key is nearest to t; nullopt when empty.
template <typename T, typename Key>
std::optional<std::size_t> nearest(const std::vector<T>& sorted, std::int64_t t, Key key) {
  const auto it = std::partition_point(sorted.begin(), sorted.end(), [&](const T& e) { return key(e) < t; });
  if (it == sorted.end() && it == sorted.begin()) return std::nullopt;
  if (it == sorted.end() || (it != sorted.begin() && t - key(*(it - 1)) < key(*it) - t))
    return static_cast<std::size_t>(it - 1 - sorted.begin());
  return static_cast<std::size_t>(it - sorted.begin());
}

std::string seconds(std::int64_t usec) {
  return std::to_string(static_cast<double>(usec) * 1e-6) + " s";
}

}  // namespace

struct MkvRecording::Demuxer {
  AVFormatContext* ctx = nullptr;
  AVPacket* packet = av_packet_alloc();
  ~Demuxer() {
    av_packet_free(&packet);
    avformat_close_input(&ctx);
  }
};

MkvRecording::MkvRecording(const std::string& file, const std::optional<std::string>& bodies_json)
    : file_(file), demux_(std::make_unique<Demuxer>()) {
  if (!std::filesystem::is_regular_file(file)) throw InputError(file + ": no such file");
  if (!demux_->packet) throw std::bad_alloc();
  // FFmpeg reports the IMU track (S_K4A/IMU), which it cannot decode, at its default level: expected here.
  // Errors are still printed; a host that chose its own level keeps it.
  if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_ERROR);
  if (const int rc = avformat_open_input(&demux_->ctx, file.c_str(), nullptr, nullptr); rc < 0)
    throw InputError(file + ": cannot read it as Matroska (" + avError(rc) +
                     "): truncated, or not a recording");
  AVFormatContext* ctx = demux_->ctx;
  // Settings the camera cannot know (artery side, patient, camera → base) from REC.yaml beside REC.mkv.
  if (const auto yaml = std::filesystem::path(file).replace_extension(".yaml"); std::filesystem::exists(yaml))
    config_ = readRecordingYaml(yaml.string());
  if (std::string(ctx->iformat->name).find("matroska") == std::string::npos)
    throw InputError(file + ": is " + ctx->iformat->name + ", not Matroska (k4arecorder writes .mkv)");

  // Tracks by their k4arecorder title; the codec parameters come from the track headers, nothing is decoded.
  std::string titles;
  const AVStream* attachment = nullptr;
  for (unsigned i = 0; i < ctx->nb_streams; ++i) {
    AVStream* s = ctx->streams[i];
    const auto title = tag(s->metadata, "title");
    if (s->codecpar->codec_type == AVMEDIA_TYPE_ATTACHMENT) {
      if (tag(s->metadata, "filename") == "calibration.json") attachment = s;
    } else {
      titles += (titles.empty() ? "" : ", ") + title.value_or("untitled");
    }
    if (title == "DEPTH") depth_stream_ = static_cast<int>(i);
    if (title == "COLOR") colour_stream_ = static_cast<int>(i);
    s->discard = AVDISCARD_ALL;
  }
  if (depth_stream_ < 0)
    throw InputError(file + ": no DEPTH track (tracks: " + (titles.empty() ? "none" : titles) +
                     "); was it recorded with depth OFF or PASSIVE_IR?");
  AVStream* depth = ctx->streams[depth_stream_];
  depth->discard = AVDISCARD_DEFAULT;
  const auto mode_tag = tag(depth->metadata, "K4A_DEPTH_MODE");
  const auto mode_name = mode_tag ? mode_tag : tag(ctx->metadata, "K4A_DEPTH_MODE");
  if (!mode_name) throw InputError(file + ": DEPTH track has no K4A_DEPTH_MODE tag");
  try {
    config_.depth_mode = depthModeFromString(*mode_name);  // the camera's word over the side file's
  } catch (const InputError& e) {
    throw InputError(file + ": K4A_DEPTH_MODE: " + e.what());
  }
  const auto g = geometry(config_.depth_mode);
  const AVCodecParameters* dp = depth->codecpar;
  if (dp->codec_id != AV_CODEC_ID_RAWVIDEO || dp->codec_tag != MKTAG('b', '1', '6', 'g'))
    throw InputError(file + ": DEPTH track is " + avcodec_get_name(dp->codec_id) + " (FourCC '" +
                     fourcc(dp->codec_tag) + "'), not raw 16-bit grey (b16g)");
  if (dp->width != g.width || dp->height != g.height)
    throw InputError(file + ": DEPTH track is " + std::to_string(dp->width) + "x" +
                     std::to_string(dp->height) + " but " + *mode_name + " is " + std::to_string(g.width) +
                     "x" + std::to_string(g.height));

  if (!attachment)
    throw InputError(file +
                     ": no calibration.json attachment (k4arecorder stores the factory calibration there)");
  std::string text(reinterpret_cast<const char*>(attachment->codecpar->extradata),
                   static_cast<std::size_t>(std::max(0, attachment->codecpar->extradata_size)));
  while (!text.empty() && text.back() == '\0') text.pop_back();  // the SDK strips the trailing NUL too
  calibration_ = parseCalibrationJson(text, file + ": calibration.json attachment");

  if (colour_stream_ >= 0 && calibration_.colour) {
    AVStream* colour = ctx->streams[colour_stream_];
    const auto colour_tag = tag(colour->metadata, "K4A_COLOR_MODE");
    if (!colour_tag) throw InputError(file + ": COLOR track has no K4A_COLOR_MODE tag");
    ColourStream c;
    try {
      c.mode = colourModeFromString(*colour_tag);
    } catch (const InputError& e) {
      throw InputError(file + ": K4A_COLOR_MODE: " + e.what());
    }
    c.intrinsics = calibration_.colourIntrinsics(c.mode.resolution);
    c.colour_from_depth.linear() = calibration_.colour->rotation;
    c.colour_from_depth.translation() = calibration_.colour->translation_m;
    colour_ = c;
    colour->discard = AVDISCARD_DEFAULT;
  } else {
    colour_stream_ = -1;  // no colour track, or no colour camera in the calibration to register it with
  }

  // Block timecodes count from the first capture; K4A_START_OFFSET_NS is that capture's device time.
  const auto offset = tag(ctx->metadata, "K4A_START_OFFSET_NS");
  char* end = nullptr;
  const long long offset_ns = offset ? std::strtoll(offset->c_str(), &end, 10) : 0;
  if (offset && (end == offset->c_str() || *end != '\0' || offset_ns < 0))
    throw InputError(file + ": K4A_START_OFFSET_NS is '" + *offset + "', not a count of nanoseconds");
  index(offset_ns / 1000);
  if (bodies_json) matchBodies(*bodies_json);
}

MkvRecording::~MkvRecording() = default;

void MkvRecording::index(std::int64_t start_offset_usec) {
  AVFormatContext* ctx = demux_->ctx;
  AVPacket* pkt = demux_->packet;
  const AVStream* depth = ctx->streams[depth_stream_];
  const auto g = geometry(config_.depth_mode);
  const int depth_bytes = g.width * g.height * 2;
  std::vector<std::int64_t> colour_pts;
  std::int64_t depth_period_us = 0;
  int rc = 0;
  while ((rc = av_read_frame(ctx, pkt)) >= 0) {
    const std::int64_t pts = pkt->pts != AV_NOPTS_VALUE ? pkt->pts : pkt->dts;
    if (pkt->stream_index == depth_stream_) {
      const auto t_us = av_rescale_q(pts, depth->time_base, AVRational{1, 1000000});
      if (pkt->size != depth_bytes || (pkt->flags & AV_PKT_FLAG_CORRUPT))
        throw InputError(file_ + ": depth frame " + std::to_string(captures_.size()) + " at " +
                         seconds(t_us) + " holds " + std::to_string(pkt->size) + " bytes, expected " +
                         std::to_string(depth_bytes) + " (truncated or corrupt)");
      depth_period_us = av_rescale_q(pkt->duration, depth->time_base, AVRational{1, 1000000});
      captures_.push_back({pts, t_us + start_offset_usec, std::nullopt, {}});
    } else if (pkt->stream_index == colour_stream_) {
      colour_pts.push_back(pts);
    }
    av_packet_unref(pkt);
  }
  if (rc != AVERROR_EOF)
    throw InputError(file_ + ": read error after " + std::to_string(captures_.size()) + " depth frames (" +
                     avError(rc) + ")");
  if (captures_.empty()) throw InputError(file_ + ": the DEPTH track holds no complete frame (truncated?)");
  // The capture period: from the timecodes when there are several frames, else the block's duration.
  const auto n = std::ssize(captures_);
  if (n > 1) depth_period_us = (captures_.back().timestamp_usec - captures_.front().timestamp_usec) / (n - 1);
  // FFmpeg drops a block cut off by the end of the file without a word: compare with the segment's duration
  // (the last block of any track; IMU and colour blocks may end up to a capture period after the last depth
  // frame, so two periods are allowed).
  const std::int64_t last_us = captures_.back().timestamp_usec - start_offset_usec;
  if (ctx->duration != AV_NOPTS_VALUE) {
    const std::int64_t duration_us =
        av_rescale_q(ctx->duration, AVRational{1, AV_TIME_BASE}, AVRational{1, 1000000});
    if (last_us + 2 * std::max<std::int64_t>(depth_period_us, 1000) < duration_us)
      throw InputError(file_ + ": truncated: the recording lasts " + seconds(duration_us) +
                       " but its last complete depth frame is at " + seconds(last_us));
  }
  // The colour image of a capture shares its timecode, up to K4A_DEPTH_DELAY_NS: take the nearest within half
  // a depth period.
  const AVRational colour_tb =
      colour_stream_ >= 0 ? ctx->streams[colour_stream_]->time_base : depth->time_base;
  for (auto& c : captures_) {
    const auto t = av_rescale_q(c.depth_pts, depth->time_base, colour_tb);
    const auto best = nearest(colour_pts, t, [](std::int64_t pts) { return pts; });
    const auto half =
        av_rescale_q(std::max<std::int64_t>(depth_period_us / 2, 1), AVRational{1, 1000000}, colour_tb);
    if (best && std::llabs(colour_pts[*best] - t) <= half) c.colour_pts = colour_pts[*best];
  }
}

void MkvRecording::matchBodies(const std::string& bodies_json) {
  const auto frames = readBodyTrackingJson(bodies_json);
  std::vector<bool> matched(captures_.size(), false);
  for (const auto& bf : frames) {
    // captures_ is not empty (index() checked), so there is a nearest one.
    const std::size_t best =
        *nearest(captures_, bf.timestamp_usec, [](const Capture& c) { return c.timestamp_usec; });
    if (std::llabs(captures_[best].timestamp_usec - bf.timestamp_usec) > kBodyMatchTolerance_us)
      throw InputError(bodies_json + ": frame_id " + std::to_string(bf.frame_id) + " has timestamp_usec " +
                       std::to_string(bf.timestamp_usec) + ", which no depth frame of " + file_ +
                       " has (nearest " + std::to_string(captures_[best].timestamp_usec) +
                       "): body tracking of another recording?");
    captures_[best].bodies = bf.bodies;
    matched[best] = true;
  }
  for (std::size_t i = 0; i < captures_.size(); ++i)
    if (!matched[i])
      throw InputError(bodies_json + ": no frame for depth frame " + std::to_string(i) + " of " + file_ +
                       " (timestamp_usec " + std::to_string(captures_[i].timestamp_usec) + ")");
}

std::vector<std::uint8_t> MkvRecording::readPacket(int stream, std::int64_t pts) const {
  AVFormatContext* ctx = demux_->ctx;
  AVPacket* pkt = demux_->packet;
  if (const int rc = av_seek_frame(ctx, stream, pts, AVSEEK_FLAG_BACKWARD); rc < 0)
    throw InputError(file_ + ": cannot seek to timecode " + std::to_string(pts) + " (" + avError(rc) + ")");
  int rc = 0;
  while ((rc = av_read_frame(ctx, pkt)) >= 0) {
    const std::int64_t t = pkt->pts != AV_NOPTS_VALUE ? pkt->pts : pkt->dts;
    if (pkt->stream_index == stream && t >= pts) {
      std::vector<std::uint8_t> data;
      if (t == pts) data.assign(pkt->data, pkt->data + pkt->size);
      av_packet_unref(pkt);
      if (data.empty()) break;
      return data;
    }
    av_packet_unref(pkt);
  }
  throw InputError(file_ + ": the block at timecode " + std::to_string(pts) + " of track " +
                   std::to_string(stream) + " is gone after seeking (" + (rc < 0 ? avError(rc) : "skipped") +
                   ")");
}

RecordingFrame MkvRecording::frame(int index) const {
  if (index < 0 || index >= frameCount())
    throw InputError(file_ + ": frame " + std::to_string(index) + " out of range (0.." +
                     std::to_string(frameCount() - 1) + ")");
  const auto& c = captures_[static_cast<std::size_t>(index)];
  const auto data = readPacket(depth_stream_, c.depth_pts);
  const auto g = geometry(config_.depth_mode);
  RecordingFrame f;
  f.index = index;
  f.timestamp_usec = c.timestamp_usec;
  f.bodies = c.bodies;
  f.depth_mm.create(g.height, g.width, CV_16UC1);
  // b16g is big-endian (the SDK byte-swaps on write).
  for (int v = 0; v < g.height; ++v) {
    auto* row = f.depth_mm.ptr<std::uint16_t>(v);
    const std::uint8_t* src = data.data() + static_cast<std::size_t>(v) * g.width * 2;
    for (int u = 0; u < g.width; ++u) row[u] = static_cast<std::uint16_t>((src[2 * u] << 8) | src[2 * u + 1]);
  }
  return f;
}

cv::Mat MkvRecording::colourImage(int index) const {
  if (index < 0 || index >= frameCount())
    throw InputError(file_ + ": frame " + std::to_string(index) + " out of range");
  if (!colour_) throw InputError(file_ + ": no COLOR track (or no colour camera in its calibration)");
  const auto& c = captures_[static_cast<std::size_t>(index)];
  if (!c.colour_pts) return {};
  auto data = readPacket(colour_stream_, *c.colour_pts);
  const auto g = geometry(colour_->mode.resolution);
  const auto raw = [&](int rows, int type, std::size_t bytes) {
    if (data.size() != bytes)
      throw InputError(file_ + ": colour frame " + std::to_string(index) + " holds " +
                       std::to_string(data.size()) + " bytes, expected " + std::to_string(bytes));
    return cv::Mat(rows, g.width, type, data.data());
  };
  const auto w = static_cast<std::size_t>(g.width), h = static_cast<std::size_t>(g.height);
  cv::Mat bgr;
  switch (colour_->mode.format) {
    case ColourFormat::kMjpg:
      bgr = cv::imdecode(cv::Mat(1, static_cast<int>(data.size()), CV_8UC1, data.data()), cv::IMREAD_COLOR);
      break;
    case ColourFormat::kNv12:
      cv::cvtColor(raw(g.height * 3 / 2, CV_8UC1, w * h * 3 / 2), bgr, cv::COLOR_YUV2BGR_NV12);
      break;
    case ColourFormat::kYuy2:
      cv::cvtColor(raw(g.height, CV_8UC2, w * h * 2), bgr, cv::COLOR_YUV2BGR_YUY2);
      break;
    case ColourFormat::kBgra:
      cv::cvtColor(raw(g.height, CV_8UC4, w * h * 4), bgr, cv::COLOR_BGRA2BGR);
      break;
  }
  if (bgr.empty() || bgr.cols != g.width || bgr.rows != g.height)
    throw InputError(file_ + ": colour frame " + std::to_string(index) + " does not decode to a " +
                     std::to_string(g.width) + "x" + std::to_string(g.height) + " " +
                     toString(colour_->mode) + " image");
  return bgr;
}

}  // namespace sonopath::perception
