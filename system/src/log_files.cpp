#include "sonopath/system/log_files.hpp"

#include <cmath>
#include <cstdio>

#include "sonopath/core/error.hpp"

namespace sonopath::system {

namespace {

// The 6-vectors' columns: <prefix>_<axis>_<unit>, the translational unit for x y z, the rotational for rx ry
// rz.
void vectorHeader(FILE* f, const char* prefix, const char* unit, const char* rot_unit) {
  for (const char* a : {"x", "y", "z"}) std::fprintf(f, ",%s_%s_%s", prefix, a, unit);
  for (const char* a : {"rx", "ry", "rz"}) std::fprintf(f, ",%s_%s_%s", prefix, a, rot_unit);
}

// Seven digits: K_d = s K_g can be checked from the file to 1e-6.
void vectorFields(FILE* f, const core::Vector6d& v) {
  for (int i = 0; i < 6; ++i) std::fprintf(f, ",%.7g", v[i]);
}

}  // namespace

CycleCsvWriter::CycleCsvWriter(const std::string& path) : file_(path) {
  FILE* f = file_.get();
  std::fputs(
      "t_s,mode,a_h,a_p,a_f,path_error_m,err_m,rot_err_rad,w_d_rad_per_s,xd_x_m,xd_y_m,xd_z_m,x_x_m,x_y_m,x_"
      "z_m,fz_N",
      f);
  for (int i = 1; i <= 7; ++i) std::fprintf(f, ",tau%d_Nm", i);
  for (int i = 1; i <= 7; ++i) std::fprintf(f, ",q%d_rad", i);
  std::fputs(
      ",t_p_s,touching,contact_force_N,grabbed,stopped,flags,tank_J,tank_injected_W,tank_dissipated_W,"
      "tank_deficit_J,stiffness_scale",
      f);
  vectorHeader(f, "e", "m", "rad");
  vectorHeader(f, "de", "m_per_s", "rad_per_s");
  vectorHeader(f, "kd", "N_per_m", "Nm_per_rad");
  vectorHeader(f, "cd", "Ns_per_m", "Nms_per_rad");
  vectorHeader(f, "fe", "N", "Nm");
  vectorHeader(f, "fb", "N", "Nm");
  std::fputc('\n', f);
}

void CycleCsvWriter::write(const CycleLog& c) {
  FILE* f = file_.get();
  std::fprintf(f, "%.3f,%s,%.9g,%.9g,%.9g,%.9g,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.3f", c.t_s,
               navigation::modeName(c.mode), c.a_h, c.a_p, c.a_f, c.path_error_m, c.error.head<3>().norm(),
               c.error.tail<3>().norm(), c.w_d_rad_per_s, c.x_d.x(), c.x_d.y(), c.x_d.z(), c.x.x(), c.x.y(),
               c.x.z(), c.fz_N);
  for (int i = 0; i < 7; ++i) std::fprintf(f, ",%.4f", c.tau_Nm[i]);
  for (int i = 0; i < 7; ++i) std::fprintf(f, ",%.5f", c.q[i]);
  std::fprintf(f, ",%.3f,%d,%.3f,%d,%d,%u,%.9g,%.5f,%.5f,%.5f,%.9g", c.t_p_s, c.touching, c.contact_force_N,
               c.grabbed, c.stopped, static_cast<unsigned>(c.flags), c.tank_J, c.tank_injected_W,
               c.tank_dissipated_W, c.tank_deficit_J, c.stiffness_scale);
  vectorFields(f, c.error);
  vectorFields(f, c.error_rate);
  vectorFields(f, c.stiffness);
  vectorFields(f, c.damping);
  vectorFields(f, c.wrench);
  vectorFields(f, c.wrench_bias);
  std::fputc('\n', f);
}

void writeCycleCsv(const std::string& path, const std::vector<CycleLog>& cycles) {
  CycleCsvWriter w(path);
  for (const auto& c : cycles) w.write(c);
  w.close();
}

FrameCsvWriter::FrameCsvWriter(const std::string& path) : file_(path) {
  std::fputs(
      "capture_s,valid,perception_ms,surface_err_mm,reason,origin_sigma_mm,azimuth_sigma_deg,from_surface,"
      "origin_err_mm,azimuth_err_deg\n",
      file_.get());
}

void FrameCsvWriter::write(const FrameLog& fr) {
  const auto scaled = [](const std::optional<double>& v, double k) { return v ? k * *v : -1.0; };  // −1: none
  std::fprintf(file_.get(), "%.3f,%d,%.2f,%.2f,\"%s\",%.2f,%.2f,%d,%.2f,%.2f\n", fr.capture_s, fr.valid,
               fr.perception_ms, scaled(fr.surface_err_m, 1e3), core::invalidReasonName(fr.reason),
               scaled(fr.origin_sigma_m, 1e3), scaled(fr.azimuth_sigma_rad, 180.0 / M_PI), fr.from_surface,
               scaled(fr.origin_err_m, 1e3), scaled(fr.azimuth_err_rad, 180.0 / M_PI));
}

void writeFrameCsv(const std::string& path, const std::vector<FrameLog>& frames) {
  FrameCsvWriter w(path);
  for (const auto& f : frames) w.write(f);
  w.close();
}

}  // namespace sonopath::system
