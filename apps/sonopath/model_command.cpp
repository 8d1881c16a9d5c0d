#include "model_command.hpp"

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli.hpp"
#include "sonopath/control/controller_params.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/core/config_tree.hpp"

namespace sonopath::apps {

namespace {

core::JointVector jointVector(const std::string& text, const std::string& what) {
  const auto v = toNumbers(text, core::kJoints, what);
  return Eigen::Map<const core::JointVector>(v.data());
}

template <typename Derived>
nlohmann::json rows(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    out.push_back(m.cols() == 1 ? row[0] : row);
  }
  return out;
}

nlohmann::json pose(const Eigen::Isometry3d& p) {
  const Eigen::Quaterniond q(p.linear());
  return {{"position_m", rows(p.translation())},
          {"rotation", rows(p.linear())},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

template <typename Derived>
void print(std::ostream& out, const std::string& title, const Eigen::MatrixBase<Derived>& m) {
  out << title << '\n';
  const Eigen::IOFormat format(6, 0, "  ", "\n", "  ", "", "", "");
  if (m.cols() == 1)
    out << m.transpose().format(format) << "\n\n";
  else
    out << m.format(format) << "\n\n";
}

struct ModelOptions {
  std::string q, dq;
  ConfigOptions config;
  bool json = false;
};

int printModel(const ModelOptions& o) {
  const auto model = control::RobotModel::fromRobotConfig(o.config.system().robot, dataDir());
  const core::JointVector q = jointVector(o.q, "--q");
  const core::JointVector dq = o.dq.empty() ? core::JointVector::Zero() : jointVector(o.dq, "--dq");

  control::RobotModelData data(model);
  control::RobotTerms terms;
  if (!data.compute(q, dq, terms)) throw control::ModelError("the KDL solvers failed at this state");
  const Eigen::Isometry3d flange = model.flangePose(q), tcp = model.tcpPose(q);
  std::vector<int> outside;
  const auto& l = model.limits();
  for (int j = 0; j < core::kJoints; ++j)
    if (q[j] < l.q_min[j] || q[j] > l.q_max[j]) {
      outside.push_back(j + 1);
      std::cerr << "sonopath: warning: q" << j + 1 << " = " << q[j] << " rad is outside [" << l.q_min[j]
                << ", " << l.q_max[j] << "]\n";
    }

  if (o.json) {
    const nlohmann::json j = {{"q_rad", rows(q)},
                              {"dq_rad_per_s", rows(dq)},
                              {"flange", pose(flange)},
                              {"tcp", pose(tcp)},
                              {"jacobian", rows(terms.jacobian)},
                              {"jacobian_dot_qdot", rows(terms.jacobian_dot_qdot)},
                              {"mass_matrix", rows(terms.mass)},
                              {"coriolis_Nm", rows(terms.coriolis)},
                              {"gravity_Nm", rows(terms.gravity)},
                              {"moving_mass_kg", model.movingMass()},
                              {"joints_outside_limits", outside}};
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  std::cout << std::fixed << std::setprecision(6);
  print(std::cout, "flange position [m] (base frame)", flange.translation());
  print(std::cout, "flange rotation (flange → base)", flange.linear());
  print(std::cout, "probe tip (TCP) position [m]", tcp.translation());
  print(std::cout, "probe tip (TCP) rotation (probe → base)", tcp.linear());
  print(std::cout, "J(q) at the TCP, base frame (rows vx vy vz wx wy wz)", terms.jacobian);
  print(std::cout, "J̇(q, q̇) q̇ [m/s², rad/s²]", terms.jacobian_dot_qdot);
  print(std::cout, "M(q) [kg·m²]", terms.mass);
  print(std::cout, "C(q, q̇) q̇ [N·m]", terms.coriolis);
  print(std::cout, "g(q) [N·m]", terms.gravity);
  std::cout << "moving mass (links 1–7 and the tool) [kg]: " << model.movingMass() << '\n';
  return 0;
}

}  // namespace

Command modelCommand(CLI::App& root) {
  auto* app = root.add_subcommand("model", "The robot model at one state: poses, J, J̇q̇, M, C q̇, g");
  app->footer("Prints to standard output (--json: as JSON); writes no file.");
  auto o = std::make_shared<ModelOptions>();
  app->add_option("--q", o->q, "the joint angles (rad)")->required()->type_name("Q1,...,Q7");
  app->add_option("--dq", o->dq, "the joint velocities (rad/s; default: 0)")->type_name("DQ1,...,DQ7");
  o->config.addTo(*app);
  app->add_flag("--json", o->json, "print JSON");
  return {app, [o] { return printModel(*o); }};
}

}  // namespace sonopath::apps
