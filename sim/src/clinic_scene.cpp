#include "sonopath/sim/clinic_scene.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace sonopath::sim {

using perception::kJointCount;
using perception::kJointNames;

namespace {

struct V3 {
  double x, y, z;
};
using SiteMap = std::map<std::string, V3>;

// Seated patient, body frame at the pelvis (x forward, y left, z up). Head and neck joints live on their own
// bodies below. Left side listed; the right side mirrors y.
const SiteMap kPatientTorso = {{"PELVIS", {0, 0, 0}},
                               {"SPINE_NAVEL", {0, 0, 0.22}},
                               {"SPINE_CHEST", {0, 0, 0.45}},
                               {"CLAVICLE_LEFT", {0.02, 0.045, 0.69}},
                               {"SHOULDER_LEFT", {-0.01, 0.18, 0.67}},
                               {"ELBOW_LEFT", {0.02, 0.21, 0.40}},
                               {"WRIST_LEFT", {0.26, 0.19, 0.30}},
                               {"HAND_LEFT", {0.33, 0.17, 0.30}},
                               {"HANDTIP_LEFT", {0.40, 0.16, 0.30}},
                               {"THUMB_LEFT", {0.32, 0.13, 0.33}},
                               {"HIP_LEFT", {0, 0.09, 0}},
                               {"KNEE_LEFT", {0.44, 0.10, 0.02}},
                               {"ANKLE_LEFT", {0.46, 0.10, -0.42}},
                               {"FOOT_LEFT", {0.58, 0.10, -0.50}}};
const SiteMap kHead = {{"HEAD", {0, 0, 0.07}},
                       {"NOSE", {0.105, 0, 0.085}},
                       {"EYE_LEFT", {0.085, 0.032, 0.11}},
                       {"EAR_LEFT", {0.0, 0.077, 0.085}}};
// Standing doctor, body frame at the pelvis facing the patient. The right hand is its own body.
const SiteMap kDoctorBody = {{"PELVIS", {0, 0, 0}},
                             {"SPINE_NAVEL", {0, 0, 0.2}},
                             {"SPINE_CHEST", {0, 0, 0.42}},
                             {"NECK", {0, 0, 0.62}},
                             {"CLAVICLE_LEFT", {0.02, 0.045, 0.58}},
                             {"SHOULDER_LEFT", {-0.01, 0.19, 0.55}},
                             {"ELBOW_LEFT", {0.02, 0.21, 0.27}},
                             {"WRIST_LEFT", {0.05, 0.22, 0.02}},
                             {"HAND_LEFT", {0.06, 0.22, -0.06}},
                             {"HANDTIP_LEFT", {0.07, 0.22, -0.13}},
                             {"THUMB_LEFT", {0.09, 0.20, -0.04}},
                             {"HIP_LEFT", {0, 0.09, 0}},
                             {"KNEE_LEFT", {0.02, 0.10, -0.45}},
                             {"ANKLE_LEFT", {0, 0.10, -0.88}},
                             {"FOOT_LEFT", {0.1, 0.10, -0.93}},
                             {"HEAD", {0, 0, 0.82}},
                             {"NOSE", {0.10, 0, 0.84}},
                             {"EYE_LEFT", {0.08, 0.03, 0.87}},
                             {"EAR_LEFT", {0, 0.075, 0.84}},
                             {"ELBOW_RIGHT", {0.12, -0.22, 0.32}}};
const SiteMap kDoctorHand = {{"WRIST_RIGHT", {0, 0, 0.08}},
                             {"HAND_RIGHT", {0, 0, 0}},
                             {"HANDTIP_RIGHT", {0, 0, -0.08}},
                             {"THUMB_RIGHT", {0.04, 0, 0.02}}};

// Adds the mirrored _RIGHT entry of every _LEFT one not already present.
SiteMap mirrored(const SiteMap& left) {
  SiteMap out = left;
  for (const auto& [name, p] : left) {
    const auto pos = name.find("_LEFT");
    if (pos == std::string::npos) continue;
    const auto right = name.substr(0, pos) + "_RIGHT";
    if (!out.count(right)) out[right] = {p.x, -p.y, p.z};
  }
  return out;
}

std::string v(const V3& p) {
  std::ostringstream s;
  s << p.x << ' ' << p.y << ' ' << p.z;
  return s.str();
}

void sites(std::ostringstream& x, const std::string& prefix, const SiteMap& map) {
  for (const auto& [name, p] : map)
    x << "<site name='" << prefix << name << "' pos='" << v(p) << "' size='0.005'/>\n";
}

void capsule(std::ostringstream& x, const SiteMap& map, const char* a, const char* b, double r) {
  x << "<geom type='capsule' fromto='" << v(map.at(a)) << ' ' << v(map.at(b)) << "' size='" << r << "'/>\n";
}

void limbs(std::ostringstream& x, const SiteMap& m, bool right_arm) {
  for (const char* side : {"LEFT", "RIGHT"}) {
    const std::string s = side;
    const auto n = [&](const char* j) { return std::string(j) + "_" + s; };
    capsule(x, m, n("CLAVICLE").c_str(), n("SHOULDER").c_str(), 0.035);
    capsule(x, m, n("SHOULDER").c_str(), n("ELBOW").c_str(), 0.045);
    if (s == "LEFT" || right_arm) {
      capsule(x, m, n("ELBOW").c_str(), n("WRIST").c_str(), 0.035);
      capsule(x, m, n("WRIST").c_str(), n("HANDTIP").c_str(), 0.025);
    }
    capsule(x, m, n("HIP").c_str(), n("KNEE").c_str(), 0.075);
    capsule(x, m, n("KNEE").c_str(), n("ANKLE").c_str(), 0.05);
  }
}

std::string neckMesh(const PatientShape& s) {
  constexpr int kSegments = 96;
  std::ostringstream vert, face;
  for (double z : {s.neck_bottom_m, s.neck_top_m})
    for (int i = 0; i < kSegments; ++i) {
      const double t = 2 * M_PI * i / kSegments;
      vert << s.neck_semi_ap_m * std::cos(t) << ' ' << s.neck_semi_lateral_m * std::sin(t) << ' ' << z << ' ';
    }
  vert << "0 0 " << s.neck_bottom_m << " 0 0 " << s.neck_top_m;
  const int bc = 2 * kSegments, tc = bc + 1;
  for (int i = 0; i < kSegments; ++i) {
    const int j = (i + 1) % kSegments;
    // Counter-clockwise seen from outside.
    face << i << ' ' << j << ' ' << kSegments + j << ' ' << i << ' ' << kSegments + j << ' ' << kSegments + i
         << ' ';
    face << tc << ' ' << kSegments + i << ' ' << kSegments + j << ' ' << bc << ' ' << j << ' ' << i << ' ';
  }
  return "<mesh name='neck' vertex='" + vert.str() + "' face='" + face.str() + "'/>";
}

constexpr const char* kInertial = "<inertial pos='0 0 0' mass='1' diaginertia='0.01 0.01 0.01'/>\n";

// The room and the people's solids (m). Positions are in their body's frame (above); ellipsoids and boxes
// by their semi-axes, x forward, y left, z up.
struct Solid {
  V3 pos, size;
};
constexpr double kPelvisHeight_m = 0.55;    // the seated patient's pelvis above the floor
constexpr double kNeckBaseHeight_m = 0.75;  // NECK above the pelvis
constexpr Solid kSeat = {{0.05, 0, 0.47}, {0.22, 0.24, 0.03}};
constexpr Solid kPatientTrunk = {{0, 0, 0.40}, {0.11, 0.17, 0.31}};
constexpr Solid kPatientHead = {{0.015, 0, 0.085}, {0.095, 0.075, 0.11}};  // above the neck's top
constexpr Solid kPatientJaw = {{0.06, 0, 0.0}, {0.05, 0.045, 0.035}};
constexpr V3 kDoctorPelvis = {0.30, 0.80, 0.95};  // standing at the patient's left, facing them
constexpr Solid kDoctorTrunk = {{0, 0, 0.30}, {0.12, 0.18, 0.32}};
constexpr Solid kDoctorHead = {{0.01, 0, 0.84}, {0.095, 0.075, 0.11}};
constexpr Solid kDoctorPalm = {{0, 0, 0}, {0.045, 0.015, 0.055}};
constexpr V3 kDoctorFingersFrom = {0, 0, 0.06}, kDoctorFingersTo = {0, 0, 0.11};
constexpr double kDoctorFingersRadius_m = 0.03;
constexpr double kWallSize_m = 4.0;
constexpr V3 kBackWall = {-1.3, 0, 1.5}, kSideWall = {0, 2.2, 1.5};

void ellipsoid(std::ostringstream& x, const Solid& s) {
  x << "<geom type='ellipsoid' pos='" << v(s.pos) << "' size='" << v(s.size) << "'/>\n";
}

void plane(std::ostringstream& x, const char* name, const V3& pos, const char* zaxis, const char* rgba) {
  x << "<geom name='" << name << "' type='plane' pos='" << v(pos) << "' zaxis='" << zaxis << "' size='"
    << kWallSize_m << ' ' << kWallSize_m << " 0.1' rgba='" << rgba << "'/>\n";
}

// The world around the people: light, floor, walls and the patient's seat.
void room(std::ostringstream& x) {
  x << "<light pos='1.5 -1.0 3.0' dir='-0.5 0.3 -1' diffuse='0.8 0.8 0.8'/>\n";
  plane(x, "floor", {0, 0, 0}, "0 0 1", "0.75 0.75 0.78 1");
  plane(x, "back_wall", kBackWall, "1 0 0", "0.92 0.92 0.88 1");
  plane(x, "side_wall", kSideWall, "0 -1 0", "0.9 0.9 0.86 1");
  x << "<geom name='seat' type='box' pos='" << v(kSeat.pos) << "' size='" << v(kSeat.size)
    << "' rgba='0.35 0.3 0.3 1'/>\n";
}

// The seated patient: trunk and limbs on the pelvis (sway, lean), the neck on its own tilting and twisting
// body, the head turning and nodding on the neck.
void patient(std::ostringstream& x, const PatientShape& shape) {
  const SiteMap torso = mirrored(kPatientTorso), head = mirrored(kHead);
  x << "<body name='patient' pos='0 0 " << kPelvisHeight_m << "' childclass='skin'>\n" << kInertial;
  x << "<joint name='px' type='slide' axis='1 0 0'/><joint name='py' type='slide' axis='0 1 0'/>"
       "<joint name='pz' type='slide' axis='0 0 1'/>"
       "<joint name='lean_fwd' type='hinge' axis='0 1 0'/><joint name='lean_side' type='hinge' axis='-1 0 "
       "0'/>\n";
  ellipsoid(x, kPatientTrunk);
  limbs(x, torso, true);
  sites(x, "patient_", torso);
  x << "<body name='neck' pos='0 0 " << kNeckBaseHeight_m << "'>\n" << kInertial;
  x << "<joint name='neck_tilt' type='hinge' axis='0 1 0'/><joint name='neck_twist' type='hinge' axis='0 0 "
       "1'/>\n";
  x << "<geom name='neck' type='mesh' mesh='neck'/>\n<site name='patient_NECK' pos='0 0 0' size='0.005'/>\n";
  x << "<body name='head' pos='0 0 " << shape.neck_top_m << "'>\n" << kInertial;
  x << "<joint name='head_yaw' type='hinge' axis='0 0 1'/><joint name='head_nod' type='hinge' axis='0 1 "
       "0'/>\n";
  ellipsoid(x, kPatientHead);
  ellipsoid(x, kPatientJaw);
  sites(x, "patient_", head);
  x << "</body>\n</body>\n</body>\n";
}

// The standing doctor (moved up and down only: present or away) and the right hand, which moves freely.
void doctor(std::ostringstream& x) {
  SiteMap body = mirrored(kDoctorBody);
  for (const auto& [name, p] : kDoctorHand) body.erase(name);  // the right hand is its own body
  // Local x → world −y: facing the patient.
  x << "<body name='doctor' pos='" << v(kDoctorPelvis) << "' quat='0.70710678 0 0 -0.70710678' "
    << "childclass='scrubs'>\n"
    << kInertial;
  x << "<joint name='doctor_z' type='slide' axis='0 0 1'/>\n";
  ellipsoid(x, kDoctorTrunk);
  ellipsoid(x, kDoctorHead);
  limbs(x, body, false);
  sites(x, "doctor_", body);
  x << "</body>\n";
  x << "<body name='doctor_hand' childclass='skin'>\n" << kInertial;
  x << "<joint name='hx' type='slide' axis='1 0 0'/><joint name='hy' type='slide' axis='0 1 0'/>"
       "<joint name='hz' type='slide' axis='0 0 1'/>\n";
  x << "<geom type='box' pos='" << v(kDoctorPalm.pos) << "' size='" << v(kDoctorPalm.size) << "'/>\n";
  x << "<geom type='capsule' fromto='" << v(kDoctorFingersFrom) << ' ' << v(kDoctorFingersTo) << "' size='"
    << kDoctorFingersRadius_m << "'/>\n";
  sites(x, "doctor_", kDoctorHand);
  x << "</body>\n";
}

std::string buildMjcf(const PatientShape& shape, const ArmMjcf* arm) {
  std::ostringstream x;
  x << "<mujoco model='sonopath_clinic'>\n<compiler angle='radian' inertiafromgeom='false'/>\n";
  // Nothing here is resolved by MuJoCo's contact solver: the people are posed, the probe meets the neck
  // through the tissue model (tissue_model.hpp).
  x << "<option timestep='0.001'><flag contact='disable'/></option>\n";
  // Colours are for the snapshots (scene_snapshot.hpp) only; rays and physics ignore them.
  x << "<default><default class='skin'><geom rgba='0.86 0.70 0.58 1'/></default>"
       "<default class='scrubs'><geom rgba='0.35 0.62 0.58 1'/></default></default>\n";
  x << "<visual><global offwidth='1280' offheight='960'/></visual>\n";
  x << "<asset>" << neckMesh(shape) << "</asset>\n<worldbody>\n";
  room(x);
  patient(x, shape);
  doctor(x);
  x << (arm ? arm->bodies : "") << "</worldbody>\n";
  if (arm)
    x << "<actuator>\n" << arm->actuators << "</actuator>\n<sensor>\n" << arm->sensors << "</sensor>\n";
  x << "</mujoco>\n";
  return x.str();
}

// The two parameters t (ascending) at which o + t·d crosses the ellipse (x/a)² + (y/b)² = 1, z ignored;
// nullopt when the line misses it or runs along the axis.
std::optional<std::pair<double, double>> ellipseCrossings(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                                          double a, double b) {
  const double qa = d.x() * d.x() / (a * a) + d.y() * d.y() / (b * b);
  const double qb = 2 * (o.x() * d.x() / (a * a) + o.y() * d.y() / (b * b));
  const double qc = o.x() * o.x() / (a * a) + o.y() * o.y() / (b * b) - 1;
  const double disc = qb * qb - 4 * qa * qc;
  if (!(qa > 0) || disc < 0) return std::nullopt;
  return std::pair((-qb - std::sqrt(disc)) / (2 * qa), (-qb + std::sqrt(disc)) / (2 * qa));
}

Eigen::Vector3d vec(const mjtNum* p) {
  return {p[0], p[1], p[2]};
}

}  // namespace

ClinicScene::ClinicScene(const PatientShape& shape, const ArmMjcf* arm) : shape_(shape) {
  const std::string mjcf = buildMjcf(shape, arm);
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "clinic.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(mjcf.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create the virtual scene file");
  const int idx = mj_findFileVFS(vfs.get(), name);
  std::copy(mjcf.begin(), mjcf.end(), static_cast<char*>(vfs->filedata[idx]));
  char error[1000] = "";
  {
    // MuJoCo 2.2's XML loader keeps the last model in a global (for mj_saveLastXML): scenes are built one at
    // a time, as the campaign runs episodes on several threads.
    static std::mutex loading;
    const std::lock_guard lock(loading);
    model_ = mj_loadXML(name, vfs.get(), error, sizeof error);
  }
  mj_deleteVFS(vfs.get());
  if (!model_) throw std::runtime_error(std::string("MuJoCo: cannot compile the clinic scene: ") + error);
  data_ = mj_makeData(model_);
  neck_geom_ = mj_name2id(model_, mjOBJ_GEOM, "neck");
  const int arm_root = mj_name2id(model_, mjOBJ_BODY, kArmBaseBody);
  people_joint_.resize(static_cast<std::size_t>(model_->njnt));
  for (int j = 0; j < model_->njnt; ++j) {
    int b = model_->jnt_bodyid[j];
    while (b > 0 && b != arm_root) b = model_->body_parentid[b];
    people_joint_[static_cast<std::size_t>(j)] = b != arm_root || arm_root < 0;
  }
  const auto a = [this](const char* joint) { return qposAddress(joint); };
  qpos_ = {a("px"),        a("py"),         a("pz"),       a("lean_fwd"), a("lean_side"),
           a("neck_tilt"), a("neck_twist"), a("head_yaw"), a("head_nod"), a("doctor_z"),
           a("hx"),        a("hy"),         a("hz")};
  patient_sites_ = siteIds("patient_");
  doctor_sites_ = siteIds("doctor_");
  setPose(PeoplePose{});
  rest_neck_ =
      vec(data_->site_xpos + 3 * patient_sites_[static_cast<std::size_t>(perception::JointId::kNeck)]);
}

ClinicScene::~ClinicScene() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

int ClinicScene::qposAddress(const char* joint) const {
  const int id = mj_name2id(model_, mjOBJ_JOINT, joint);
  if (id < 0) throw std::logic_error(std::string("clinic scene has no joint ") + joint);
  return model_->jnt_qposadr[id];
}

void ClinicScene::setPose(const PeoplePose& p) {
  pose_ = p;
  mjtNum* q = data_->qpos;
  // An absent person is moved far below the floor: out of every ray's way.
  constexpr double kAway = -50.0;
  q[qpos_.px] = p.patient_offset_m.x();
  q[qpos_.py] = p.patient_offset_m.y();
  q[qpos_.pz] = p.patient_offset_m.z() + (p.patient_present ? 0.0 : kAway);
  q[qpos_.lean_fwd] = p.lean_forward_rad;
  q[qpos_.lean_side] = p.lean_side_rad;
  q[qpos_.neck_tilt] = p.neck_tilt_rad;
  q[qpos_.neck_twist] = shape_.neck_twist_share * p.head_yaw_rad;
  q[qpos_.head_yaw] = (1.0 - shape_.neck_twist_share) * p.head_yaw_rad;
  q[qpos_.head_nod] = p.head_nod_rad;
  q[qpos_.doctor_z] = p.doctor_present ? 0.0 : kAway;
  q[qpos_.hx] = p.doctor_hand_m.x();
  q[qpos_.hy] = p.doctor_hand_m.y();
  q[qpos_.hz] = p.doctor_hand_m.z() + (p.doctor_present ? 0.0 : kAway);
  for (int j = 0; j < model_->njnt; ++j)  // people are posed, never moving on their own
    if (people_joint_[static_cast<std::size_t>(j)]) data_->qvel[model_->jnt_dofadr[j]] = 0.0;
  mj_kinematics(model_, data_);
}

ClinicScene::SiteIds ClinicScene::siteIds(const std::string& prefix) const {
  SiteIds ids{};
  for (std::size_t j = 0; j < ids.size(); ++j) {
    const std::string name = prefix + std::string(kJointNames[j]);
    ids[j] = mj_name2id(model_, mjOBJ_SITE, name.c_str());
    if (ids[j] < 0) throw std::logic_error("clinic scene has no site " + name);
  }
  return ids;
}

perception::Body ClinicScene::joints(const SiteIds& sites, int id, const Eigen::Isometry3d& f) const {
  perception::Body b;
  b.id = id;
  for (std::size_t j = 0; j < sites.size(); ++j) b.joints_m[j] = f * vec(data_->site_xpos + 3 * sites[j]);
  return b;
}

perception::Body ClinicScene::patientJoints(const Eigen::Isometry3d& f) const {
  return joints(patient_sites_, kPatientBodyId, f);
}
perception::Body ClinicScene::doctorJoints(const Eigen::Isometry3d& f) const {
  return joints(doctor_sites_, kDoctorBodyId, f);
}

namespace {
Eigen::Isometry3d bodyPose(const mjModel* m, const mjData* d, const char* name) {
  const int b = mj_name2id(m, mjOBJ_BODY, name);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = vec(d->xpos + 3 * b);
  t.linear() = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
  return t;
}
}  // namespace

NeckSurface ClinicScene::neckSurface() const {
  NeckSurface s;
  s.pose = bodyPose(model_, data_, "neck");
  s.semi_lateral_m = shape_.neck_semi_lateral_m;
  s.semi_ap_m = shape_.neck_semi_ap_m;
  s.z_min_m = shape_.neck_bottom_m;
  s.z_max_m = shape_.neck_top_m;
  return s;
}

Eigen::Isometry3d ClinicScene::headPose() const {
  return bodyPose(model_, data_, "head");
}
Eigen::Isometry3d ClinicScene::torsoPose() const {
  return bodyPose(model_, data_, "patient");
}

double ClinicScene::castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, int* geom) const {
  int g = -1;
  const double t = mj_ray(model_, data_, origin.data(), dir.data(), nullptr, 1, -1, &g);
  if (geom) *geom = g;
  return t;
}

std::vector<int> ClinicScene::geomsInCone(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
                                          double half_angle_rad) const {
  std::vector<int> out;
  for (int g = 0; g < model_->ngeom; ++g) {
    // mj_ray's own exclusions for a null geomgroup: invisible geoms (geom or material alpha 0).
    const int mat = model_->geom_matid[g];
    if (model_->geom_rgba[4 * g + 3] == 0 || (mat >= 0 && model_->mat_rgba[4 * mat + 3] == 0)) continue;
    if (model_->geom_type[g] == mjGEOM_PLANE) {
      out.push_back(g);
      continue;
    }
    const Eigen::Vector3d to_centre = Eigen::Map<const Eigen::Vector3d>(data_->geom_xpos + 3 * g) - origin;
    // 1 mm beyond the bounding sphere: the neck's exact surface bulges ≤ 0.03 mm past its mesh's, and a geom
    // tested needlessly costs time, never a wrong depth.
    const double dist = to_centre.norm(), radius = model_->geom_rbound[g] + 0.001;
    if (dist <= radius) {
      out.push_back(g);
      continue;
    }
    const double angle = std::acos(std::clamp(axis.dot(to_centre) / dist, -1.0, 1.0));
    if (angle <= half_angle_rad + std::asin(radius / dist) + 1e-9) out.push_back(g);
  }
  return out;
}

double ClinicScene::castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                            const std::vector<int>& among, const NeckSurface& neck, int* geom) const {
  double best = -1;
  int best_geom = -1;
  for (int g : among) {
    double t;
    if (g == neck_geom_)
      t = neck.castRay(origin, dir);
    else if (model_->geom_type[g] == mjGEOM_MESH)
      t = mj_rayMesh(model_, data_, g, origin.data(), dir.data());
    else
      t = mju_rayGeom(data_->geom_xpos + 3 * g, data_->geom_xmat + 9 * g, model_->geom_size + 3 * g,
                      origin.data(), dir.data(), model_->geom_type[g]);
    if (t >= 0 && (best < 0 || t < best)) best = t, best_geom = g;
  }
  if (geom) *geom = best_geom;
  return best;
}

double NeckSurface::distance(const Eigen::Vector3d& p_world, Eigen::Vector3d* inward_normal) const {
  const Eigen::Vector3d l = pose.inverse() * p_world;
  const double a = semi_ap_m, b = semi_lateral_m;  // ellipse x = a cos t, y = b sin t
  // Closest point on the ellipse: coarse scan, then Newton on the angle.
  double best_t = 0, best_d = 1e9;
  for (int i = 0; i < 720; ++i) {
    const double t = 2 * M_PI * i / 720;
    const double d = std::hypot(a * std::cos(t) - l.x(), b * std::sin(t) - l.y());
    if (d < best_d) best_d = d, best_t = t;
  }
  double t = best_t;
  for (int it = 0; it < 20; ++it) {
    const double c = std::cos(t), s = std::sin(t);
    // f(t) = d/dt ½|e(t) − q|² = (a c − qx)(−a s) + (b s − qy)(b c)
    const double f = (a * c - l.x()) * (-a * s) + (b * s - l.y()) * (b * c);
    const double df = (a * a - b * b) * (s * s - c * c) + l.x() * a * c + l.y() * b * s;
    if (std::abs(df) < 1e-15) break;
    t -= f / df;
  }
  const Eigen::Vector2d e(a * std::cos(t), b * std::sin(t));
  if (inward_normal) {
    const Eigen::Vector3d outward(e.x() / (a * a), e.y() / (b * b), 0);
    *inward_normal = -(pose.linear() * outward.normalized());
  }
  return (e - l.head<2>()).norm();
}

bool NeckSurface::withinHeight(const Eigen::Vector3d& p_world) const {
  const double z = (pose.inverse() * p_world).z();
  return z >= z_min_m && z <= z_max_m;
}

double NeckSurface::castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const {
  const Eigen::Isometry3d inv = pose.inverse();
  const Eigen::Vector3d o = inv * origin, d = inv.linear() * dir;
  const double a = semi_ap_m, b = semi_lateral_m;
  const auto inside = [&](const Eigen::Vector3d& p) {
    return p.x() * p.x() / (a * a) + p.y() * p.y() / (b * b) <= 1;
  };
  double best = -1;
  const auto take = [&](double t) {
    if (t >= 0 && (best < 0 || t < best)) best = t;
  };
  if (const auto crossings = ellipseCrossings(o, d, a, b))
    for (double t : {crossings->first, crossings->second})
      if (const double z = o.z() + t * d.z(); z >= z_min_m && z <= z_max_m) take(t);
  if (d.z() != 0)
    for (double z : {z_min_m, z_max_m})
      if (const double t = (z - o.z()) / d.z(); inside(o + t * d)) take(t);
  return best;
}

std::optional<Eigen::Vector3d> NeckSurface::exitPoint(const Eigen::Vector3d& origin,
                                                      const Eigen::Vector3d& dir) const {
  const Eigen::Isometry3d inv = pose.inverse();
  const auto crossings = ellipseCrossings(inv * origin, inv.linear() * dir, semi_ap_m, semi_lateral_m);
  if (!crossings || crossings->second <= 0) return std::nullopt;
  return origin + crossings->second * dir;
}

}  // namespace sonopath::sim
