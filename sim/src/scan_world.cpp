#include "sonopath/sim/scan_world.hpp"

#include <mujoco/mujoco.h>

#include <stdexcept>

#include "sonopath/control/inverse_kinematics.hpp"
#include "sonopath/core/random_vector.hpp"
#include "sonopath/core/so3.hpp"
#include "sonopath/sim/arm_mjcf.hpp"

namespace sonopath::sim {

namespace {

Eigen::Vector3d vec(const mjtNum* p) {
  return {p[0], p[1], p[2]};
}
Eigen::Matrix3d mat(const mjtNum* p) {
  return Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(p);
}

int require(int id, const char* what) {
  if (id < 0) throw std::logic_error(std::string("scan world: the arm's MJCF has no ") + what);
  return id;
}

}  // namespace

ScanWorld::ScanWorld(const control::RobotDescription& arm, const PatientShape& shape,
                     const system::SimulationParams& p, std::uint64_t seed)
    : params_(p), arm_(arm), rng_(seed) {
  const ArmMjcf mjcf = armMjcf(arm, p.arm_base);
  scene_ = std::make_unique<ClinicScene>(shape, &mjcf);
  const mjModel* m = scene_->mujocoModel();
  probe_body_ = require(mj_name2id(m, mjOBJ_BODY, kProbeBody), "probe body");
  tcp_site_ = require(mj_name2id(m, mjOBJ_SITE, kTcpSite), "TCP site");
  mount_site_ = require(mj_name2id(m, mjOBJ_SITE, kProbeMountSite), "probe mount site");
  force_adr_ = m->sensor_adr[require(mj_name2id(m, mjOBJ_SENSOR, kWristForceSensor), "wrist force sensor")];
  torque_adr_ =
      m->sensor_adr[require(mj_name2id(m, mjOBJ_SENSOR, kWristTorqueSensor), "wrist torque sensor")];
  const std::string& first =
      arm.links.front().revolute ? arm.links.front().joint_name : arm.links[1].joint_name;
  const int joint = require(mj_name2id(m, mjOBJ_JOINT, first.c_str()), "first arm joint");
  arm_qpos_ = m->jnt_qposadr[joint];
  arm_dof_ = m->jnt_dofadr[joint];
}

ScanWorld::~ScanWorld() = default;

double ScanWorld::timestep() const {
  return scene_->mujocoModel()->opt.timestep;
}

void ScanWorld::reset(const core::JointVector& q, const PeoplePose& people) {
  mjModel* m = scene_->mujocoModel();
  mjData* d = scene_->mujocoData();
  mj_resetData(m, d);
  for (int i = 0; i < core::kJoints; ++i) d->qpos[arm_qpos_ + i] = q[i];
  scene_->setPose(people);
  mj_forward(m, d);  // the sensors at rest
  readTruth();
  truth_.wrench_at_tcp.setZero();  // so the first step adds no work
  truth_.environment_work_J = 0.0;
  last_tcp_ = truth_.tcp;
}

Eigen::Vector3d ScanWorld::gripPoint() const {
  const mjData* d = scene_->mujocoData();
  const Eigen::Vector3d mount = vec(d->site_xpos + 3 * mount_site_), tcp = vec(d->site_xpos + 3 * tcp_site_);
  return mount + params_.grip_offset_m * (tcp - mount).normalized();
}

void ScanWorld::step(const core::JointVector& tau, const PeoplePose& people, const ProbeDisturbance& dist) {
  mjModel* m = scene_->mujocoModel();
  mjData* d = scene_->mujocoData();
  const NeckSurface neck_before = scene_->neckSurface();
  scene_->setPose(people);
  mj_step1(m, d);  // positions and velocities of this instant
  applyForces(dist, neck_before);
  for (int i = 0; i < core::kJoints; ++i) d->ctrl[i] = tau[i];
  mj_step2(m, d);  // accelerations (and the wrist sensor) at this instant, then the integration
}

void ScanWorld::applyForces(const ProbeDisturbance& dist, const NeckSurface& neck_before) {
  const mjModel* m = scene_->mujocoModel();
  mjData* d = scene_->mujocoData();
  readTruth();
  // The last step's wrench (still in truth_) over the move it made.
  core::Vector6d moved;
  moved.head<3>() = truth_.tcp.translation() - last_tcp_.translation();
  moved.tail<3>() =
      core::orientationError(Eigen::Quaterniond(truth_.tcp.linear()), Eigen::Quaterniond(last_tcp_.linear()));
  truth_.environment_work_J += truth_.wrench_at_tcp.dot(moved);
  last_tcp_ = truth_.tcp;
  const double dt = m->opt.timestep;
  // The skin moves with the patient: the tissue's damping and friction see the tip's velocity relative to it.
  const NeckSurface neck = scene_->neckSurface();
  const Eigen::Vector3d tip = truth_.tcp.translation();
  const Eigen::Vector3d skin_velocity = (neck.pose * (neck_before.pose.inverse() * tip) - tip) / dt;
  truth_.contact = tissueContact(neck, tip, truth_.tcp_velocity_m_per_s - skin_velocity, params_.tissue);

  truth_.grip_force_N.setZero();
  truth_.grip_torque_Nm.setZero();
  const Eigen::Vector3d grip = gripPoint();
  if (dist.grabbed) {
    mjtNum v[6];  // the probe body's velocity at its origin: angular, linear (world)
    mj_objectVelocity(m, d, mjOBJ_BODY, probe_body_, v, 0);
    const Eigen::Vector3d w(v[0], v[1], v[2]), v_origin(v[3], v[4], v[5]);
    const Eigen::Vector3d v_grip = v_origin + w.cross(grip - vec(d->xpos + 3 * probe_body_));
    truth_.grip_force_N =
        params_.grip_stiffness_N_per_m * (dist.grip_target_m - grip) - params_.grip_damping_Ns_per_m * v_grip;
    const Eigen::Quaterniond attitude(truth_.tcp.linear());
    truth_.grip_torque_Nm =
        -params_.grip_rot_stiffness_Nm_per_rad * core::orientationError(attitude, dist.grip_attitude) -
        params_.grip_rot_damping_Nms_per_rad * w;
  }
  const Eigen::Vector3d f_tip = truth_.contact.force_on_probe_N + dist.push_N;
  truth_.wrench_at_tcp.head<3>() = f_tip + truth_.grip_force_N;
  truth_.wrench_at_tcp.tail<3>() = (grip - tip).cross(truth_.grip_force_N) + truth_.grip_torque_Nm;

  // xfrc_applied acts at the body's centre of mass.
  const Eigen::Vector3d com = vec(d->xipos + 3 * probe_body_);
  const Eigen::Vector3d force = truth_.wrench_at_tcp.head<3>();
  const Eigen::Vector3d torque = truth_.wrench_at_tcp.tail<3>() + (tip - com).cross(force);
  for (int i = 0; i < 3; ++i) {
    d->xfrc_applied[6 * probe_body_ + i] = force[i];
    d->xfrc_applied[6 * probe_body_ + 3 + i] = torque[i];
  }
}

void ScanWorld::readTruth() {
  const mjModel* m = scene_->mujocoModel();
  const mjData* d = scene_->mujocoData();
  truth_.tcp.translation() = vec(d->site_xpos + 3 * tcp_site_);
  truth_.tcp.linear() = mat(d->site_xmat + 9 * tcp_site_);
  mjtNum v[6];
  mj_objectVelocity(m, d, mjOBJ_SITE, tcp_site_, v, 0);
  truth_.tcp_velocity_m_per_s = Eigen::Vector3d(v[3], v[4], v[5]);
}

core::JointVector ScanWorld::jointPositions() const {
  const mjData* d = scene_->mujocoData();
  core::JointVector q;
  for (int i = 0; i < core::kJoints; ++i) q[i] = d->qpos[arm_qpos_ + i];
  return q;
}

Eigen::Vector3d ScanWorld::sensorForceBias() const {
  const Eigen::Matrix3d r = mat(scene_->mujocoData()->site_xmat + 9 * mount_site_);
  return -(params_.arm_base.linear().transpose() * (r * params_.sensor.force_bias_N));  // f_env = m a − f
}

control::RobotState ScanWorld::robotState(double time_s) {
  const mjData* d = scene_->mujocoData();
  control::RobotState s;
  s.time_s = time_s;
  for (int i = 0; i < core::kJoints; ++i) {
    s.q[i] = d->qpos[arm_qpos_ + i];
    s.dq[i] = d->qvel[arm_dof_ + i];
  }
  // The sensor reads the flange's load on the probe (mount frame). Newton–Euler on the probe with its known
  // mass, CoM and inertia and its measured motion (an accelerometer and gyro on the probe, as inertia-
  // compensated F/T setups have) turns that into the environment's wrench; gravity compensation alone would
  // leave −m·a in f_e, which the controller's f_e feed-forward turns into a delayed acceleration feedback.
  const mjModel* m = scene_->mujocoModel();
  const Eigen::Matrix3d r = mat(d->site_xmat + 9 * mount_site_);
  const Eigen::Vector3d mount = vec(d->site_xpos + 3 * mount_site_);
  const Eigen::Vector3d com = mount + r * arm_.tool.com_m;
  // At the CoM (MuJoCo's body frame is the inertial one): angular, linear, world. MuJoCo's linear
  // acceleration is a − g (its recursion starts from the world accelerating at −g), what an accelerometer
  // reads.
  mjtNum acc[6], vel[6];
  mj_objectAcceleration(m, d, mjOBJ_BODY, probe_body_, acc, 0);
  mj_objectVelocity(m, d, mjOBJ_BODY, probe_body_, vel, 0);
  const Eigen::Vector3d alpha(acc[0], acc[1], acc[2]), a_com(acc[3], acc[4], acc[5]),
      w(vel[0], vel[1], vel[2]);
  const Eigen::Matrix3d inertia = r * arm_.tool.inertia_kgm2.asDiagonal() * r.transpose();  // about the CoM

  std::normal_distribution<double> gauss(0.0, 1.0);
  const auto noise = [&](double sigma) -> Eigen::Vector3d {
    return sigma * core::randomVector3(gauss, rng_);
  };
  const Eigen::Vector3d f_flange = r * (vec(d->sensordata + force_adr_) + params_.sensor.force_bias_N +
                                        noise(params_.sensor.force_noise_N));
  const Eigen::Vector3d t_flange = r * (vec(d->sensordata + torque_adr_) + params_.sensor.torque_bias_Nm +
                                        noise(params_.sensor.torque_noise_Nm));
  const double mass = arm_.tool.mass_kg;
  const Eigen::Vector3d f_env = mass * a_com - f_flange;
  const Eigen::Vector3d t_env_com =
      inertia * alpha + w.cross(inertia * w) - (t_flange + (mount - com).cross(f_flange));
  const Eigen::Vector3d tcp = vec(d->site_xpos + 3 * tcp_site_);
  const Eigen::Vector3d t_env_tcp = t_env_com + (com - tcp).cross(f_env);
  const Eigen::Matrix3d base_from_world = params_.arm_base.linear().transpose();
  s.wrench_ext_base.head<3>() = base_from_world * f_env;
  s.wrench_ext_base.tail<3>() = base_from_world * t_env_tcp;
  return s;
}

core::JointVector scanStartPose(const control::RobotModel& model, ScanWorld& world) {
  world.reset(core::JointVector::Zero(), PeoplePose{});  // against the seated patient at rest
  const NeckSurface neck = world.scene().neckSurface();
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
  tcp.translation() = neck.pose * Eigen::Vector3d(0.03, -(neck.semi_lateral_m + 0.22), 0.06);
  tcp.linear().col(0) = Eigen::Vector3d::UnitZ();
  tcp.linear().col(1) = Eigen::Vector3d::UnitX();
  tcp.linear().col(2) = Eigen::Vector3d::UnitY();
  const auto ik = control::solveInverseKinematicsFromSeeds(model, world.armBase().inverse() * tcp);
  if (!ik.converged)
    throw std::runtime_error(
        "scan world: the arm cannot reach its start pose (" + std::to_string(ik.position_error_m) + " m, " +
        std::to_string(ik.orientation_error_rad) + " rad off): move scan_world's arm base");
  return ik.q;
}

}  // namespace sonopath::sim
