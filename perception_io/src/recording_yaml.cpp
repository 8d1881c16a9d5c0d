#include "sonopath/perception_io/recording_yaml.hpp"

#include <Eigen/LU>
#include <iomanip>
#include <sstream>

#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/perception_io/output_file.hpp"

namespace sonopath::perception {

RecordingConfig readRecordingYaml(const std::string& path) {
  try {
    const auto tree = core::ConfigTree::fromFile(path);
    // A misspelt key would otherwise be ignored and its default used without a word.
    static const auto keys = core::ConfigTree::fromString(
        "depth_mode: NFOV_UNBINNED\nartery_side: right\npatient_body_id: 0\n"
        "camera_to_base: {rotation: [], translation: []}\n",
        "recording.yaml's keys");
    tree.checkKeysAgainst(keys);
    RecordingConfig c;
    try {
      c.depth_mode = depthModeFromString(tree.getString("depth_mode", "NFOV_UNBINNED"));
    } catch (const InputError& e) {
      throw InputError(path + ": depth_mode: " + e.what());
    }
    const auto side = tree.getString("artery_side", "right");
    if (side == "left")
      c.artery_side = ArterySide::kLeft;
    else if (side == "right")
      c.artery_side = ArterySide::kRight;
    else
      throw InputError(path + ": artery_side must be 'left' or 'right', got '" + side + "'");
    if (tree.has("patient_body_id")) c.patient_body_id = tree.getInt("patient_body_id", 0);
    if (tree.has("camera_to_base")) {
      const auto rot = tree.getDoubles("camera_to_base.rotation");
      const auto tr = tree.getDoubles("camera_to_base.translation");
      if (!rot || rot->size() != 9) throw InputError(path + ": camera_to_base.rotation must hold 9 numbers");
      if (!tr || tr->size() != 3) throw InputError(path + ": camera_to_base.translation must hold 3 numbers");
      Eigen::Matrix3d r;
      for (int i = 0; i < 9; ++i) r(i / 3, i % 3) = (*rot)[static_cast<std::size_t>(i)];
      if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-4) || r.determinant() < 0)
        throw InputError(path + ": camera_to_base.rotation is not a rotation matrix");
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.linear() = r;
      t.translation() = Eigen::Vector3d((*tr)[0], (*tr)[1], (*tr)[2]);
      c.base_from_camera = t;
    }
    return c;
  } catch (const ConfigError& e) {
    throw InputError(e.what());
  }
}

void writeRecordingYaml(const std::string& path, const RecordingConfig& config) {
  std::ostringstream out;
  out << std::setprecision(10);
  out << "depth_mode: " << toString(config.depth_mode) << "\n";
  out << "artery_side: " << toString(config.artery_side) << "\n";
  if (config.patient_body_id) out << "patient_body_id: " << *config.patient_body_id << "\n";
  if (config.base_from_camera) {
    const auto& r = config.base_from_camera->linear();
    const auto& t = config.base_from_camera->translation();
    out << "camera_to_base:\n  rotation: [";
    for (int i = 0; i < 9; ++i) out << r(i / 3, i % 3) << (i < 8 ? ", " : "]\n");
    out << "  translation: [" << t.x() << ", " << t.y() << ", " << t.z() << "]\n";
  }
  writeOutputFile(path, out.str(), "recording config");
}

}  // namespace sonopath::perception
