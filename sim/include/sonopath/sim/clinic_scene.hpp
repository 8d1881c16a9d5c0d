#pragma once
// The MuJoCo world shared by the synthetic recordings and the closed-loop simulator: a seated patient with an
// elliptic-cylinder neck, a doctor whose hand moves, walls and floor. People are posed kinematically
// (mj_kinematics); body-tracking joints are MuJoCo sites named after the k4abt joints.

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sonopath/perception/body.hpp"
#include "sonopath/sim/arm_mjcf.hpp"
#include "sonopath/sim/patient_shape.hpp"
#include "sonopath/sim/people_pose.hpp"

struct mjModel_;
struct mjData_;

namespace sonopath::sim {

// The neck surface truth: the elliptic cylinder (x/semi_ap)² + (y/semi_lateral)² = 1 in `pose`'s frame (x
// forward, y to the patient's left, z up the neck), z in [z_min, z_max].
struct NeckSurface {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // world ← neck (origin at NECK, z up the neck)
  double semi_lateral_m = 0, semi_ap_m = 0;                // along local y (left–right), x (front–back)
  double z_min_m = 0, z_max_m = 0;

  // Distance from a point to the (infinite) cylinder surface, and the inward unit normal at the closest
  // point.
  double distance(const Eigen::Vector3d& p_world, Eigen::Vector3d* inward_normal = nullptr) const;
  // Whether a point lies between the neck's ends (z in [z_min, z_max] in `pose`'s frame).
  bool withinHeight(const Eigen::Vector3d& p_world) const;
  // Distance along dir (in units of |dir|) to where the ray from `origin` (outside) first meets the closed
  // neck — the cylinder between z_min and z_max and its two flat ends — or -1.
  double castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;
  // Where the ray from `origin` (inside) along `dir` leaves the surface; nullopt if it does not.
  std::optional<Eigen::Vector3d> exitPoint(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;
};

class ClinicScene {
 public:
  static constexpr int kPatientBodyId = 1;
  static constexpr int kDoctorBodyId = 2;

  // With `arm`, the arm stands in the scene too (scan_world.hpp steps it); its geoms then occlude rays.
  explicit ClinicScene(const PatientShape& shape = {}, const ArmMjcf* arm = nullptr);
  ~ClinicScene();
  ClinicScene(const ClinicScene&) = delete;
  ClinicScene& operator=(const ClinicScene&) = delete;

  void setPose(const PeoplePose& pose);
  const PeoplePose& pose() const { return pose_; }

  // Joint positions of a person in the frame `frame_from_world` maps into (e.g. the camera).
  perception::Body patientJoints(const Eigen::Isometry3d& frame_from_world) const;
  perception::Body doctorJoints(const Eigen::Isometry3d& frame_from_world) const;
  NeckSurface neckSurface() const;      // world frame
  Eigen::Isometry3d headPose() const;   // world ← head (x forward, z up)
  Eigen::Isometry3d torsoPose() const;  // world ← patient torso (pelvis)
  // Distance along dir (any length; result in units of |dir|) to the first surface, or -1; geom id out.
  double castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, int* geom) const;
  // The geoms a ray from `origin` within `half_angle_rad` of the unit `axis` can hit, by their bounding
  // spheres (planes always). mj_ray tests every geom on every ray; a camera's rays come in small bundles that
  // most geoms miss, so casting among these alone gives the same depth far faster.
  std::vector<int> geomsInCone(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
                               double half_angle_rad) const;
  // castRay over `among` only (from geomsInCone), the same as castRay when the ray lies in that cone —
  // except that the neck is `neck`, the exact surface its 96-sided mesh approximates (≤ 0.03 mm apart).
  double castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const std::vector<int>& among,
                 const NeckSurface& neck, int* geom) const;
  bool isNeckGeom(int geom) const { return geom == neck_geom_; }
  // World position the camera looks at by default (slightly above NECK at rest).
  Eigen::Vector3d restNeck() const { return rest_neck_; }

  // The compiled model and its data, for the simulator that steps the arm (scan_world.cpp). setPose() zeroes
  // the people's joint velocities and leaves the arm's state alone.
  mjModel_* mujocoModel() const { return model_; }
  mjData_* mujocoData() const { return data_; }

 private:
  using SiteIds = std::array<int, perception::kJointCount>;  // by JointId
  perception::Body joints(const SiteIds& sites, int id, const Eigen::Isometry3d& frame_from_world) const;
  int qposAddress(const char* joint) const;
  SiteIds siteIds(const std::string& prefix) const;

  // The qpos addresses of the people's joints, looked up once.
  struct PeopleQpos {
    int px, py, pz, lean_fwd, lean_side, neck_tilt, neck_twist, head_yaw, head_nod, doctor_z, hx, hy, hz;
  };

  PatientShape shape_;
  PeoplePose pose_;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  int neck_geom_ = -1;
  std::vector<bool> people_joint_;  // by joint id: a scripted person's joint (not the arm's)
  PeopleQpos qpos_{};
  SiteIds patient_sites_{}, doctor_sites_{};
  Eigen::Vector3d rest_neck_;
};

}  // namespace sonopath::sim
