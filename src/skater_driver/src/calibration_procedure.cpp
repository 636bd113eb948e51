// The calibrate service's procedure (calibration_procedure.h).
#include "skater_driver/calibration_procedure.h"

#include <sys/stat.h>

#include <cstdio>
#include <stdexcept>
#include <vector>

namespace skater_driver
{
PotCalibration fitCalibration(const CalibrationData& d, const std::array<skater_description::JointLimits, 2>& limits,
                              const std::string& stamp)
{
  PotCalibration cal;
  cal.fitted = true;
  cal.stamp = stamp;
  for (int a = 0; a < 2; ++a)
  {
    const std::vector<double> lo(d.counts[a][0].begin(), d.counts[a][0].begin() + d.n[a][0]);
    const std::vector<double> hi(d.counts[a][1].begin(), d.counts[a][1].begin() + d.n[a][1]);
    cal.arm[a] = fitPotentiometer(lo, limits[a].lower, hi, limits[a].upper);
  }
  return cal;
}

PotCalibration startupCalibration(const std::string& file, const std::array<PotMap, 2>& nominal, std::string& note)
{
  struct stat st;
  if (!file.empty() && ::stat(file.c_str(), &st) == 0)
  {
    note = "potentiometer calibration loaded from " + file;
    return PotCalibration::loadYaml(file);
  }
  PotCalibration cal;
  cal.arm = nominal;
  cal.fitted = false;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "no calibration file (%s): using the nominal potentiometer map (gain %.6g rad/count, offset %.4g rad); "
                "run the calibrate service",
                file.empty() ? "~calibration_file not set" : file.c_str(), nominal[0].gain, nominal[0].offset);
  note = buf;
  return cal;
}

CalibrationProcedure::CalibrationProcedure(LoopClient& client, const Controller& controller,
                                           const PotCalibration& initial, double stop_timeout)
  : client_(client), controller_(controller), stop_timeout_(stop_timeout), current_(initial)
{
}

PotCalibration CalibrationProcedure::current() const
{
  std::lock_guard<std::mutex> l(m_);
  return current_;
}

CalibrationOutcome CalibrationProcedure::run(const std::string& file, const std::string& stamp)
{
  CalibrationOutcome out;
  std::unique_lock<std::mutex> one(run_mutex_, std::try_to_lock);
  if (!one.owns_lock())
  {
    out.message = "calibration refused: another calibration is running";
    return out;
  }
  Request r;
  r.type = Request::kCalibrate;
  const uint32_t id = client_.submit(r);
  Event e;
  if (!id || !client_.waitReply(id, e, 2.0))
  {
    out.message =
        std::string("calibration refused: ") + (id ? "no answer from the real-time loop" : "request queue full");
    return out;
  }
  if (e.type != Event::kAccepted)
  {
    out.message = "calibration refused: " + refusalText(e);
    return out;
  }
  // each arm: two stops and the way back, each within the timeout
  const double timeout = 4 * stop_timeout_ + 20.0;
  if (!client_.waitReply(id, e, timeout, Event::kCalibrationData, Event::kRejected))
  {
    char b[96];
    std::snprintf(b, sizeof b, "calibration did not finish within %g s", timeout);
    out.message = b;
    return out;
  }
  if (e.type == Event::kRejected)
  {
    out.message = std::string("calibration failed: ") + codeText(e.code);
    return out;
  }
  // the loop no longer writes the readings (it holds; a new calibration would have to be accepted)
  const RigDynamics& dyn = controller_.dynamics();
  try
  {
    out.cal = fitCalibration(controller_.calibrationData(), { { dyn.limit(0), dyn.limit(1) } }, stamp);
  }
  catch (const std::exception& ex)
  {
    out.message = std::string("calibration fit failed: ") + ex.what();
    return out;
  }
  Request ap;
  ap.type = Request::kApplyCalibration;
  ap.maps = out.cal.arm;
  if (!client_.call(ap).ok())
  {
    out.message = "could not apply the calibration";
    return out;
  }
  out.applied = true;
  {
    std::lock_guard<std::mutex> l(m_);
    current_ = out.cal;
  }
  const auto& a = out.cal.arm;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "arm1 gain %.6g offset %.5f (residual %.2g rad), arm2 gain %.6g offset %.5f (residual %.2g rad)",
                a[0].gain, a[0].offset, a[0].residual, a[1].gain, a[1].offset, a[1].residual);
  out.message = buf;
  out.success = true;
  if (file.empty())
    return out;
  try
  {
    out.cal.saveYaml(file);
    out.saved_to = file;
  }
  catch (const std::exception& ex)
  {
    out.success = false;
    out.message += std::string("; not saved: ") + ex.what();
  }
  return out;
}

}  // namespace skater_driver
