#include "sonopath/system/log_files.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

#include "sonopath/core/error.hpp"

namespace sonopath::system {

namespace {

using File = std::unique_ptr<FILE, int (*)(FILE*)>;

// A full disk shows only when the buffer is flushed: the close is checked too.
void closeChecked(File f, const std::string& path) {
  FILE* raw = f.release();
  const bool failed = std::ferror(raw) != 0;
  if (std::fclose(raw) != 0 || failed) throw InputError(path + ": cannot write (a write failed)");
}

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

void writeCycleCsv(const std::string& path, const std::vector<CycleLog>& cycles) {
  File f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw InputError(path + ": cannot write");
  std::fputs(
      "t_s,mode,a_h,a_p,a_f,path_error_m,err_m,rot_err_rad,w_d_rad_per_s,xd_x_m,xd_y_m,xd_z_m,x_x_m,x_y_m,x_"
      "z_m,fz_N",
      f.get());
  for (int i = 1; i <= 7; ++i) std::fprintf(f.get(), ",tau%d_Nm", i);
  for (int i = 1; i <= 7; ++i) std::fprintf(f.get(), ",q%d_rad", i);
  std::fputs(
      ",t_p_s,touching,contact_force_N,grabbed,stopped,flags,tank_J,tank_injected_W,tank_dissipated_W,"
      "tank_deficit_J,stiffness_scale",
      f.get());
  vectorHeader(f.get(), "e", "m", "rad");
  vectorHeader(f.get(), "de", "m_per_s", "rad_per_s");
  vectorHeader(f.get(), "kd", "N_per_m", "Nm_per_rad");
  vectorHeader(f.get(), "cd", "Ns_per_m", "Nms_per_rad");
  vectorHeader(f.get(), "fe", "N", "Nm");
  vectorHeader(f.get(), "fb", "N", "Nm");
  std::fputc('\n', f.get());
  for (const auto& c : cycles) {
    std::fprintf(f.get(), "%.3f,%s,%.9g,%.9g,%.9g,%.9g,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.3f",
                 c.t_s, navigation::modeName(c.mode), c.a_h, c.a_p, c.a_f, c.path_error_m,
                 c.error.head<3>().norm(), c.error.tail<3>().norm(), c.w_d_rad_per_s, c.x_d.x(), c.x_d.y(),
                 c.x_d.z(), c.x.x(), c.x.y(), c.x.z(), c.fz_N);
    for (int i = 0; i < 7; ++i) std::fprintf(f.get(), ",%.4f", c.tau_Nm[i]);
    for (int i = 0; i < 7; ++i) std::fprintf(f.get(), ",%.5f", c.q[i]);
    std::fprintf(f.get(), ",%.3f,%d,%.3f,%d,%d,%u,%.9g,%.5f,%.5f,%.5f,%.9g", c.t_p_s, c.touching,
                 c.contact_force_N, c.grabbed, c.stopped, static_cast<unsigned>(c.flags), c.tank_J,
                 c.tank_injected_W, c.tank_dissipated_W, c.tank_deficit_J, c.stiffness_scale);
    vectorFields(f.get(), c.error);
    vectorFields(f.get(), c.error_rate);
    vectorFields(f.get(), c.stiffness);
    vectorFields(f.get(), c.damping);
    vectorFields(f.get(), c.wrench);
    vectorFields(f.get(), c.wrench_bias);
    std::fputc('\n', f.get());
  }
  closeChecked(std::move(f), path);
}

void writeFrameCsv(const std::string& path, const std::vector<FrameLog>& frames) {
  File f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw InputError(path + ": cannot write");
  std::fputs(
      "capture_s,valid,perception_ms,surface_err_mm,reason,origin_sigma_mm,azimuth_sigma_deg,from_surface,"
      "origin_err_mm,azimuth_err_deg\n",
      f.get());
  const auto scaled = [](const std::optional<double>& v, double k) { return v ? k * *v : -1.0; };  // −1: none
  for (const auto& fr : frames)
    std::fprintf(f.get(), "%.3f,%d,%.2f,%.2f,\"%s\",%.2f,%.2f,%d,%.2f,%.2f\n", fr.capture_s, fr.valid,
                 fr.perception_ms, scaled(fr.surface_err_m, 1e3), core::invalidReasonName(fr.reason),
                 scaled(fr.origin_sigma_m, 1e3), scaled(fr.azimuth_sigma_rad, 180.0 / M_PI), fr.from_surface,
                 scaled(fr.origin_err_m, 1e3), scaled(fr.azimuth_err_rad, 180.0 / M_PI));
  closeChecked(std::move(f), path);
}

}  // namespace sonopath::system
