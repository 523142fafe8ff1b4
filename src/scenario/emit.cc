// The typed Scenario back to YAML (every key, numbers in shortest round-trip form), and a
// bitwise comparison of two scenarios.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "common/numfmt.h"
#include "scenario/loader.h"

namespace phrisim {

namespace {

std::string num(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  return fmt_double(x);
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string vec(const Vec& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v(i));
  return s + "]";
}

std::string mat(const Mat& m) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    s += i ? ", [" : "[";
    for (Eigen::Index j = 0; j < m.cols(); ++j) s += (j ? ", " : "") + num(m(i, j));
    s += "]";
  }
  return s + "]";
}

bool same_double(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_mat(const Mat& a, const Mat& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0);
}

// [[t, value], ...] schedules, bit for bit.
template <class T, class Same>
bool same_schedule(const std::vector<std::pair<double, T>>& a,
                   const std::vector<std::pair<double, T>>& b, Same same_value) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [&](const auto& p, const auto& q) {
           return same_double(p.first, q.first) && same_value(p.second, q.second);
         });
}

}  // namespace

std::string scenario_to_yaml(const Scenario& s) {
  std::string y;
  auto line = [&y](const std::string& text) { y += text + "\n"; };
  line("name: " + quoted(s.name));
  line("description: " + quoted(s.description));
  line("plant:");
  line("  dof: " + std::to_string(s.plant.dof()));
  line("  M: " + mat(s.plant.M));
  line("  D: " + mat(s.plant.D));
  line("  K: " + mat(s.plant.K));
  line("task:");
  line("  z0: " + vec(s.task.z0));
  line("  ref_h: " + vec(s.task.ref_h));
  line("  ref_r: " + vec(s.task.ref_r));
  if (!s.task.ref_h_schedule.empty()) {  // written only when given (like controller.arbitration)
    std::string sched = "[";
    for (size_t i = 0; i < s.task.ref_h_schedule.size(); ++i)
      sched += (i ? ", [" : "[") + num(s.task.ref_h_schedule[i].first) + ", " +
               vec(s.task.ref_h_schedule[i].second) + "]";
    line("  ref_h_schedule: " + sched + "]");
  }
  const Weights& w = s.weights;
  line("weights:");
  line("  Qhh: " + mat(w.Qhh));
  line("  Qhr: " + mat(w.Qhr));
  line("  Qrh: " + mat(w.Qrh));
  line("  Qrr: " + mat(w.Qrr));
  line("  Rh: " + mat(w.Rh));
  line("  Rr: " + mat(w.Rr));
  line("  Rhr: " + mat(w.Rhr));
  line("  Rrh: " + mat(w.Rrh));
  const ControllerSpec& c = s.controller;
  line("controller:");
  line(std::string("  type: ") + (c.switching ? "switching" : to_string(c.type)));
  if (c.alpha_schedule.empty()) {
    line("  alpha: " + num(c.alpha));
  } else {
    std::string sched = "[";
    for (size_t i = 0; i < c.alpha_schedule.size(); ++i)
      sched += (i ? ", [" : "[") + num(c.alpha_schedule[i].first) + ", " +
               num(c.alpha_schedule[i].second) + "]";
    line("  alpha: " + sched + "]");
  }
  if (c.arbitration.enabled) {
    const ArbitrationSpec& a = c.arbitration;
    line("  arbitration: {law: " + a.law + ", gain: " + num(a.gain) +
         ", alpha_min: " + num(a.alpha_min) + ", alpha_max: " + num(a.alpha_max) +
         ", rate_limit: " + num(a.rate_limit) + "}");
  }
  const SwitchingSpec& sw = c.switch_spec;
  line(std::string("  switching: {human_leads: ") + to_string(sw.human_leads) +
       ", robot_leads: " + to_string(sw.robot_leads) + ", threshold: " + num(sw.threshold) +
       ", hysteresis: " + num(sw.hysteresis) + ", blend: " + num(sw.blend) + "}");
  const HumanSpec& h = s.human;
  line("human:");
  line("  model: " + h.model);
  line("  fit: " + quoted(h.fit));
  line(std::string("  noise: {std: ") + num(h.noise.std) +
       ", kind: " + (h.noise.kind == NoiseSpec::Kind::ou ? "ou" : "white") +
       ", tau: " + num(h.noise.tau) + ", seed: " + std::to_string(h.noise.seed) + "}");
  line("  delay: " + num(h.delay));
  line("  lag: " + num(h.lag));
  line("  saturation: " + num(h.saturation));
  line("  rate_limit: " + num(h.rate_limit));
  std::string belief;
  if (h.belief.type) belief += std::string("type: ") + to_string(*h.belief.type);
  if (h.belief.alpha) belief += (belief.empty() ? "" : ", ") + ("alpha: " + num(*h.belief.alpha));
  line("  belief: {" + belief + "}");
  const SimSpec& sim = s.sim;
  line("sim:");
  line("  engine: " + sim.engine);
  line("  duration: " + num(sim.duration));
  line("  dt: " + num(sim.dt));
  line("  output_dt: " + num(sim.output_dt));
  line("  axis: " + sim.axis);
  std::string axes;
  for (const std::string& a : sim.axes) axes += (axes.empty() ? "" : ", ") + a;
  line("  axes: [" + axes + "]");
  line("  sensor: {noise_std: " + num(sim.sensor.noise_std) + ", bias: " + num(sim.sensor.bias) +
       ", filter_tau: " + num(sim.sensor.filter_tau) + ", deadband: " + num(sim.sensor.deadband) +
       ", seed: " + std::to_string(sim.sensor.seed) + "}");
  line("metrics:");
  std::string win = "[";
  for (size_t i = 0; i < s.metrics.windows.size(); ++i)
    win += (i ? ", " : "") + num(s.metrics.windows[i]);
  line("  windows: " + win + "]");
  const VideoSpec& v = s.video;
  line("video:");
  line(std::string("  enabled: ") + (v.enabled ? "true" : "false"));
  line("  width: " + std::to_string(v.width));
  line("  height: " + std::to_string(v.height));
  line("  fps: " + num(v.fps));
  line("  camera: " + v.camera);
  line("  backend: " + v.backend);
  line("  quality: " + v.quality);
  if (v.force_scale > 0) line("  force_scale: " + num(v.force_scale));  // only when given
  return y;
}

std::string scenario_difference(const Scenario& a, const Scenario& b) {
  auto d = [](bool same, const char* what) { return same ? std::string() : std::string(what); };
  auto dd = [&](double x, double y, const char* what) { return d(same_double(x, y), what); };
  auto dm = [&](const Mat& x, const Mat& y, const char* what) { return d(same_mat(x, y), what); };
  const std::string checks[] = {
      d(a.name == b.name, "name"),
      d(a.description == b.description, "description"),
      dm(a.plant.M, b.plant.M, "plant.M"),
      dm(a.plant.D, b.plant.D, "plant.D"),
      dm(a.plant.K, b.plant.K, "plant.K"),
      dm(a.task.z0, b.task.z0, "task.z0"),
      dm(a.task.ref_h, b.task.ref_h, "task.ref_h"),
      dm(a.task.ref_r, b.task.ref_r, "task.ref_r"),
      d(same_schedule(a.task.ref_h_schedule, b.task.ref_h_schedule, same_mat),
        "task.ref_h_schedule"),
      dm(a.weights.Qhh, b.weights.Qhh, "weights.Qhh"),
      dm(a.weights.Qhr, b.weights.Qhr, "weights.Qhr"),
      dm(a.weights.Qrh, b.weights.Qrh, "weights.Qrh"),
      dm(a.weights.Qrr, b.weights.Qrr, "weights.Qrr"),
      dm(a.weights.Rh, b.weights.Rh, "weights.Rh"),
      dm(a.weights.Rr, b.weights.Rr, "weights.Rr"),
      dm(a.weights.Rhr, b.weights.Rhr, "weights.Rhr"),
      dm(a.weights.Rrh, b.weights.Rrh, "weights.Rrh"),
      d(a.controller.type == b.controller.type, "controller.type"),
      d(a.controller.switching == b.controller.switching, "controller.type (switching)"),
      dd(a.controller.alpha, b.controller.alpha, "controller.alpha"),
      d(same_schedule(a.controller.alpha_schedule, b.controller.alpha_schedule, same_double),
        "controller.alpha (schedule)"),
      d(a.controller.arbitration.enabled == b.controller.arbitration.enabled,
        "controller.arbitration"),
      d(a.controller.arbitration.law == b.controller.arbitration.law, "controller.arbitration.law"),
      dd(a.controller.arbitration.gain, b.controller.arbitration.gain,
         "controller.arbitration.gain"),
      dd(a.controller.arbitration.alpha_min, b.controller.arbitration.alpha_min,
         "controller.arbitration.alpha_min"),
      dd(a.controller.arbitration.alpha_max, b.controller.arbitration.alpha_max,
         "controller.arbitration.alpha_max"),
      dd(a.controller.arbitration.rate_limit, b.controller.arbitration.rate_limit,
         "controller.arbitration.rate_limit"),
      d(a.controller.switch_spec.human_leads == b.controller.switch_spec.human_leads,
        "controller.switching.human_leads"),
      d(a.controller.switch_spec.robot_leads == b.controller.switch_spec.robot_leads,
        "controller.switching.robot_leads"),
      dd(a.controller.switch_spec.threshold, b.controller.switch_spec.threshold,
         "controller.switching.threshold"),
      dd(a.controller.switch_spec.hysteresis, b.controller.switch_spec.hysteresis,
         "controller.switching.hysteresis"),
      dd(a.controller.switch_spec.blend, b.controller.switch_spec.blend,
         "controller.switching.blend"),
      d(a.human.model == b.human.model, "human.model"),
      d(a.human.fit == b.human.fit, "human.fit"),
      dd(a.human.noise.std, b.human.noise.std, "human.noise.std"),
      d(a.human.noise.kind == b.human.noise.kind, "human.noise.kind"),
      dd(a.human.noise.tau, b.human.noise.tau, "human.noise.tau"),
      d(a.human.noise.seed == b.human.noise.seed, "human.noise.seed"),
      dd(a.human.delay, b.human.delay, "human.delay"),
      dd(a.human.lag, b.human.lag, "human.lag"),
      dd(a.human.saturation, b.human.saturation, "human.saturation"),
      dd(a.human.rate_limit, b.human.rate_limit, "human.rate_limit"),
      d(a.human.belief.type == b.human.belief.type, "human.belief.type"),
      d(a.human.belief.alpha.has_value() == b.human.belief.alpha.has_value() &&
            (!a.human.belief.alpha || same_double(*a.human.belief.alpha, *b.human.belief.alpha)),
        "human.belief.alpha"),
      d(a.sim.engine == b.sim.engine, "sim.engine"),
      dd(a.sim.duration, b.sim.duration, "sim.duration"),
      dd(a.sim.dt, b.sim.dt, "sim.dt"),
      dd(a.sim.output_dt, b.sim.output_dt, "sim.output_dt"),
      d(a.sim.axis == b.sim.axis, "sim.axis"),
      d(a.sim.axes == b.sim.axes, "sim.axes"),
      dd(a.sim.sensor.noise_std, b.sim.sensor.noise_std, "sim.sensor.noise_std"),
      dd(a.sim.sensor.bias, b.sim.sensor.bias, "sim.sensor.bias"),
      dd(a.sim.sensor.filter_tau, b.sim.sensor.filter_tau, "sim.sensor.filter_tau"),
      dd(a.sim.sensor.deadband, b.sim.sensor.deadband, "sim.sensor.deadband"),
      d(a.sim.sensor.seed == b.sim.sensor.seed, "sim.sensor.seed"),
      d(a.metrics.windows.size() == b.metrics.windows.size() &&
            std::equal(a.metrics.windows.begin(), a.metrics.windows.end(),
                       b.metrics.windows.begin(), same_double),
        "metrics.windows"),
      d(a.video.enabled == b.video.enabled, "video.enabled"),
      d(a.video.width == b.video.width, "video.width"),
      d(a.video.height == b.video.height, "video.height"),
      dd(a.video.fps, b.video.fps, "video.fps"),
      d(a.video.camera == b.video.camera, "video.camera"),
      d(a.video.backend == b.video.backend, "video.backend"),
      d(a.video.quality == b.video.quality, "video.quality"),
      dd(a.video.force_scale, b.video.force_scale, "video.force_scale"),
  };
  std::string diff;
  for (const std::string& c : checks)
    if (!c.empty()) diff += (diff.empty() ? "" : ", ") + c;
  return diff;
}

}  // namespace phrisim
