// sonopath's Python extension `_sonopath`: recordings, the neck pipeline and the robot model, with numpy
// arrays out (copies: Python owns them). sonopath's errors become Python exceptions of the same names with
// the same messages; a wrong type or shape is a TypeError or ValueError, never a crash.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sonopath/control/robot_model.hpp"
#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/core/invalid_reason.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/perception/recording_processor.hpp"
#include "sonopath/perception_io/open_recording.hpp"
#include "sonopath/perception_io/output_file.hpp"
#include "sonopath/perception_io/trajectory_json.hpp"
#include "sonopath/system/data_dir.hpp"
#include "sonopath/system/system_config.hpp"

namespace py = pybind11;
using namespace sonopath;

namespace {

using Array = py::array_t<double>;

// Rows of 3-vectors as an (n, 3) array.
template <typename Points>
Array rows3(const Points& points) {
  Array a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(points.size()); ++i)
    for (py::ssize_t k = 0; k < 3; ++k) m(i, k) = points[static_cast<std::size_t>(i)][k];
  return a;
}

Eigen::Matrix4d homogeneous(const Eigen::Isometry3d& t) {
  return t.matrix();
}

// The system config as the CLI loads it, each override as `--set key=value` would give it, read once.
system::SystemConfig loadConfig(const std::string& data_dir, const std::optional<std::string>& config,
                                const std::map<std::string, py::object>& overrides) {
  std::vector<std::string> assignments;
  for (const auto& [key, value] : overrides) {
    // Python's spelling of a bool is not YAML's; everything else (numbers, strings, lists) reads as written.
    const std::string text = py::isinstance<py::bool_>(value) ? (value.cast<bool>() ? "true" : "false")
                                                              : py::str(value).cast<std::string>();
    assignments.push_back(key + "=" + text);
  }
  return system::SystemConfig::fromConfig(system::loadSystemConfig(data_dir, config, assignments));
}

// One frame of a recording, its arrays copied out.
struct PyFrame {
  int index = 0;
  std::int64_t timestamp_usec = 0;
  py::object depth = py::none();  // uint16 (rows, cols), mm, 0 invalid; None for a point-cloud recording
  py::list bodies;                // [{id, joints: (32, 3) m}]
  perception::RecordingFrame frame;
};

PyFrame toPython(perception::RecordingFrame frame) {
  PyFrame f;
  f.index = frame.index;
  f.timestamp_usec = frame.timestamp_usec;
  if (!frame.depth_mm.empty()) {
    const cv::Mat& d = frame.depth_mm;
    py::array_t<std::uint16_t> a({d.rows, d.cols});
    auto m = a.mutable_unchecked<2>();
    for (int v = 0; v < d.rows; ++v)
      for (int u = 0; u < d.cols; ++u) m(v, u) = d.at<std::uint16_t>(v, u);
    f.depth = a;
  }
  for (const auto& b : frame.bodies) {
    py::dict body;
    body["id"] = b.id;
    body["joints"] = rows3(b.joints_m);
    f.bodies.append(body);
  }
  f.frame = std::move(frame);
  return f;
}

// A trajectory as Python sees it.
py::dict toPython(const core::ScanTrajectory& t) {
  py::dict d;
  d["index"] = t.index;
  d["timestamp_usec"] = t.timestamp_usec;
  d["valid"] = t.valid;
  d["frame_valid"] = t.frame_valid;
  d["reason"] = core::invalidReasonName(t.reason);
  d["reason_text"] = t.reasonText();
  d["scan_frame"] = homogeneous(t.frame.pose());
  d["head_angle_rad"] = t.frame.head_angle_rad;
  d["skin_points"] = rows3(t.skin_points_m);
  d["normals"] = rows3(t.normals);
  py::array_t<double> poses({static_cast<py::ssize_t>(t.poses.size()), py::ssize_t{4}, py::ssize_t{4}});
  auto m = poses.mutable_unchecked<3>();
  for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(t.poses.size()); ++i) {
    const auto& p = t.poses[static_cast<std::size_t>(i)];
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = p.orientation.toRotationMatrix();
    pose.translation() = p.position_m;
    for (py::ssize_t r = 0; r < 4; ++r)
      for (py::ssize_t c = 0; c < 4; ++c) m(i, r, c) = pose.matrix()(r, c);
  }
  d["poses"] = poses;
  return d;
}

class PyRecording {
 public:
  PyRecording(const std::string& path, const std::optional<std::string>& bodies)
      : recording_(perception::openRecording(path, bodies)) {}
  int size() const { return recording_->frameCount(); }
  PyFrame frame(int index) const {
    if (index < 0) index += size();
    if (index < 0 || index >= size())
      throw py::index_error("frame " + std::to_string(index) + " of a recording of " +
                            std::to_string(size()));
    return toPython(recording_->frame(index));
  }
  const perception::Recording& recording() const { return *recording_; }

 private:
  std::unique_ptr<perception::Recording> recording_;
};

class PyPipeline {
 public:
  PyPipeline(const PyRecording& recording, const std::string& data_dir,
             const std::optional<std::string>& config, const std::map<std::string, py::object>& overrides)
      : pipeline_(loadConfig(data_dir, config, overrides).perception, recording.recording().depthIntrinsics(),
                  recording.recording().config()) {}

  // Causal: each frame as a live system sees it, from the frames before it.
  py::dict process(const PyFrame& frame) {
    pipeline_.process(frame.frame, result_);
    return toPython(result_.trajectory);
  }
  // What `sonopath process` writes: every frame, the scan frame smoothed over the whole recording (or
  // causal).
  py::list processRecording(const PyRecording& recording, bool causal) {
    py::list out;
    perception::processRecording(
        recording.recording(), pipeline_,
        causal ? perception::FrameSmoothing::kCausal : perception::FrameSmoothing::kWholeRecording,
        [&](const perception::RecordingFrame&, perception::FrameResult& r) {
          out.append(toPython(r.trajectory));
        });
    return out;
  }

 private:
  perception::NeckPipeline pipeline_;
  perception::FrameResult result_;
};

class PyRobotModel {
 public:
  PyRobotModel(const std::string& data_dir, const std::optional<std::string>& config,
               const std::map<std::string, py::object>& overrides)
      : model_(control::RobotModel::fromRobotConfig(loadConfig(data_dir, config, overrides).robot, data_dir)),
        data_(model_) {}

  // M(q), g(q), J(q), C(q, q̇)q̇ and the probe's pose; q and dq: 7 finite numbers each.
  py::dict compute(const Eigen::VectorXd& q, const std::optional<Eigen::VectorXd>& dq) {
    const auto joints = [](const Eigen::VectorXd& v, const char* name) {
      if (v.size() != 7)
        throw py::value_error(std::string(name) + " must hold 7 joint values, got " +
                              std::to_string(v.size()));
      if (!v.allFinite()) throw py::value_error(std::string(name) + " must be finite");
      return core::JointVector(v);
    };
    const core::JointVector qv = joints(q, "q");
    const core::JointVector dqv = dq ? joints(*dq, "dq") : core::JointVector::Zero();
    if (!data_.compute(qv, dqv, terms_))
      throw std::runtime_error("the robot model's solver failed at this q");
    Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
    tcp.linear() = terms_.tcp_orientation.toRotationMatrix();
    tcp.translation() = terms_.tcp_position_m;
    py::dict d;
    d["M"] = Eigen::MatrixXd(terms_.mass);
    d["g"] = Eigen::VectorXd(terms_.gravity);
    d["J"] = Eigen::MatrixXd(terms_.jacobian);
    d["coriolis"] = Eigen::VectorXd(terms_.coriolis);
    d["tcp"] = homogeneous(tcp);
    return d;
  }

 private:
  control::RobotModel model_;
  control::RobotModelData data_;
  control::RobotTerms terms_;
};

}  // namespace

PYBIND11_MODULE(_sonopath, m) {
  m.doc() = "sonopath's C++ core (the package `sonopath` wraps it)";
  m.def(
      "find_data_dir",
      [](const std::string& prefix) { return system::findDataDir(prefix, SONOPATH_SOURCE_DATA_DIR); },
      py::arg("prefix"),
      "Where the data are: $SONOPATH_DATA_DIR, <prefix>/share/sonopath, or the source tree");

  // sonopath::Error and its kinds, as Python exceptions of the same names.
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<InputError> input_error(m, "InputError", error.ptr());
  static py::exception<ConfigError> config_error(m, "ConfigError", error.ptr());
  static py::exception<UsageError> usage_error(m, "UsageError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const UsageError& e) {
      usage_error(e.what());
    } catch (const Error& e) {
      error(e.what());
    }
  });

  // The mapping above, reachable from Python for its tests: no public call throws a UsageError (the CLI's
  // parsers do), nor an Error of a kind the translator does not list, yet a new binding may.
  struct UnlistedError : Error {
    using Error::Error;
    const char* kind() const noexcept override { return "unlisted error"; }
  };
  m.def(
      "_raise_error",
      [](const std::string& kind, const std::string& message) {
        if (kind == "input") throw InputError(message);
        if (kind == "config") throw ConfigError(message);
        if (kind == "usage") throw UsageError(message);
        if (kind == "model") throw control::ModelError(message);
        if (kind == "error") throw UnlistedError(message);
        throw std::logic_error(message);  // anything else: an internal error, Python's RuntimeError
      },
      py::arg("kind"), py::arg("message"));

  py::class_<PyFrame>(m, "Frame", "One capture of a recording.")
      .def_readonly("index", &PyFrame::index)
      .def_readonly("timestamp_usec", &PyFrame::timestamp_usec, "device timestamp")
      .def_readonly("depth", &PyFrame::depth, "uint16 (rows, cols) in mm, 0 = invalid; None for point clouds")
      .def_readonly("bodies", &PyFrame::bodies,
                    "[{'id': int, 'joints': (32, 3) array, m, depth camera frame}]");

  py::class_<PyRecording>(m, "Recording", "A recording directory or a k4arecorder .mkv.")
      .def(py::init<const std::string&, const std::optional<std::string>&>(), py::arg("path"),
           py::arg("bodies") = py::none())
      .def("__len__", &PyRecording::size)
      .def("__getitem__", &PyRecording::frame)
      .def_property_readonly("path", [](const PyRecording& r) { return r.recording().path(); })
      .def_property_readonly(
          "depth_mode",
          [](const PyRecording& r) { return perception::toString(r.recording().config().depth_mode); })
      .def_property_readonly(
          "artery_side",
          [](const PyRecording& r) {
            return r.recording().config().artery_side == perception::ArterySide::kLeft ? "left" : "right";
          })
      .def(
          "project",
          [](const PyRecording& r,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& points) {
            if (points.ndim() != 2 || points.shape(1) != 3)
              throw py::value_error("points must be an (n, 3) array of camera-frame metres");
            const auto k = r.recording().depthIntrinsics();
            const auto p = points.unchecked<2>();
            Array pixels({points.shape(0), py::ssize_t{2}});
            auto out = pixels.mutable_unchecked<2>();
            for (py::ssize_t i = 0; i < points.shape(0); ++i) {
              const auto uv = k.project(Eigen::Vector3d(p(i, 0), p(i, 1), p(i, 2)));
              out(i, 0) = uv ? uv->x() : std::numeric_limits<double>::quiet_NaN();
              out(i, 1) = uv ? uv->y() : std::numeric_limits<double>::quiet_NaN();
            }
            return pixels;
          },
          py::arg("points"), "pixels (n, 2) of camera-frame points through the lens model; NaN where none")
      .def_property_readonly("intrinsics", [](const PyRecording& r) {
        const auto k = r.recording().depthIntrinsics();
        py::dict d;
        d["width"] = k.width();
        d["height"] = k.height();
        d["fx"] = k.fx();
        d["fy"] = k.fy();
        d["cx"] = k.cx();
        d["cy"] = k.cy();
        return d;
      });

  py::class_<PyPipeline>(m, "NeckPipeline")
      .def(py::init<const PyRecording&, const std::string&, const std::optional<std::string>&,
                    const std::map<std::string, py::object>&>(),
           py::arg("recording"), py::arg("data_dir"), py::arg("config") = py::none(),
           py::arg("overrides") = std::map<std::string, py::object>{})
      .def("process", &PyPipeline::process, py::arg("frame"))
      .def("process_recording", &PyPipeline::processRecording, py::arg("recording"),
           py::arg("causal") = false);

  py::class_<PyRobotModel>(m, "RobotModel")
      .def(py::init<const std::string&, const std::optional<std::string>&,
                    const std::map<std::string, py::object>&>(),
           py::arg("data_dir"), py::arg("config") = py::none(),
           py::arg("overrides") = std::map<std::string, py::object>{})
      .def("compute", &PyRobotModel::compute, py::arg("q"), py::arg("dq") = py::none());

  m.def(
      "write_png",
      [](const std::string& path,
         const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& image) {
        if (!(image.ndim() == 2 || (image.ndim() == 3 && image.shape(2) == 3)))
          throw py::value_error("image must be (rows, cols) grey or (rows, cols, 3) RGB, uint8");
        const int rows = static_cast<int>(image.shape(0)), cols = static_cast<int>(image.shape(1));
        cv::Mat mat(rows, cols, image.ndim() == 2 ? CV_8UC1 : CV_8UC3,
                    const_cast<std::uint8_t*>(image.data()));
        cv::Mat bgr;
        if (image.ndim() == 3)
          cv::cvtColor(mat, bgr, cv::COLOR_RGB2BGR);
        else
          bgr = mat;
        perception::writeOutputFile(path, "picture",
                                    [&](const std::string& p) { return cv::imwrite(p, bgr); });
      },
      py::arg("path"), py::arg("image"),
      "writes an 8-bit grey or RGB image as PNG (checked; nothing on failure)");
  m.def(
      "read_trajectory_json",
      [](const std::string& path) {
        py::list out;
        for (const auto& t : perception::readTrajectoryJson(path)) out.append(toPython(t));
        return out;
      },
      py::arg("path"));
}
