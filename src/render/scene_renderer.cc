#include "render/scene_renderer.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "common/error.h"
#include "render/gl_context.h"
#include "render/strip_chart.h"
#include "render/video_spec.h"

namespace phrisim {
namespace {

constexpr size_t kTraceLength = 90;      // frames of end-effector path kept in the trace
constexpr size_t kTraceSegments = 30;    // line geoms drawn for it
constexpr double kArrowLength = 0.4;     // m: the default scale draws the t = 0 peak this long
constexpr int kFullTextHeight = 360;     // rows: below, a one-line text overlay
constexpr double kArrowFloor = 1.0;      // N: the default scale's peak is at least this
constexpr double kArrowsForward = 0.08;  // m towards the camera: arrows in front of the arm

// Colours: human red, robot blue, shared reference green.
constexpr float kHumanRgba[4] = {0.92f, 0.22f, 0.18f, 1.0f};
constexpr float kRobotRgba[4] = {0.20f, 0.45f, 1.00f, 1.0f};
constexpr float kSharedRgba[4] = {0.20f, 0.85f, 0.35f, 1.0f};
// The robot's estimate of the human's target (controller.human_model: estimated).
constexpr float kEstimateRgba[4] = {1.00f, 0.62f, 0.10f, 0.85f};
constexpr float kTraceRgb[3] = {1.0f, 0.45f, 0.10f};

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// mjvScene and mjrContext are structs with make/free functions: owners that free them.
struct VisScene {
  mjvScene scn;
  VisScene(const mjModel* m, int maxgeom) {
    mjv_defaultScene(&scn);
    mjv_makeScene(m, &scn, maxgeom);
  }
  ~VisScene() { mjv_freeScene(&scn); }
  VisScene(const VisScene&) = delete;
  VisScene& operator=(const VisScene&) = delete;
};
struct RenderContext {
  mjrContext con;
  RenderContext(const mjModel* m, int fontscale) {
    mjr_defaultContext(&con);
    mjr_makeContext(m, &con, fontscale);
  }
  ~RenderContext() { mjr_freeContext(&con); }
  RenderContext(const RenderContext&) = delete;
  RenderContext& operator=(const RenderContext&) = delete;
};

std::unique_ptr<mjModel, ModelDeleter> load_model(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    throw RunError("video: scene model not found: " + path.string());
  }
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m) throw RunError("video: cannot load scene model " + path.string() + ": " + error);
  return std::unique_ptr<mjModel, ModelDeleter>(m);
}

void check_setup(const RenderSetup& s) {
  for (const Problems& p :
       {check_frame_size(s.width, s.height), check_quality(s.quality), check_backend(s.backend)})
    throw_problems("video", p);
}

int body_id(const mjModel* m, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    const int id = mj_name2id(m, mjOBJ_BODY, n);
    if (id >= 0) return id;
  }
  return -1;
}

double norm(const Vec& v) { return v.size() ? v.norm() : 0.0; }

}  // namespace

void flip_rows(const uint8_t* bottom_up, uint8_t* top_down, int width, int height) {
  const size_t row = static_cast<size_t>(width) * 3;
  for (int y = 0; y < height; ++y) {
    std::memcpy(top_down + row * y, bottom_up + row * (height - 1 - y), row);
  }
}

struct SceneRenderer::Impl {
  RenderSetup setup;
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;  // our own, posed from samples only
  // Declared before the MuJoCo render context so it outlives it (mjr_freeContext needs it).
  std::unique_ptr<GlContext> gl;
  std::unique_ptr<RenderContext> rcon;
  std::unique_ptr<VisScene> vscn;
  mjvOption opt;
  mjvCamera cam;
  mjrRect viewport{0, 0, 0, 0};
  int ee_body = -1;
  std::vector<uint8_t> bottom_up;

  bool have_start = false;
  std::array<double, 3> ee_start{};
  std::deque<std::array<double, 3>> trace;
  double newton_per_metre = 0;  // the arrows' scale, fixed at the first frame
  std::unique_ptr<StripChart> chart;

  explicit Impl(const RenderSetup& s) : setup(s) {
    check_setup(setup);
    model = load_model(setup.model);
    mjModel* m = model.get();
    data.reset(mj_makeData(m));
    if (!data) throw RunError("video: mj_makeData failed for " + setup.model.string());
    ee_body = body_id(m, {"handle", "cart", "ee_link", "wrist_3_link"});
    if (ee_body < 0) ee_body = m->nbody - 1;

    mjv_defaultOption(&opt);
    mjv_defaultCamera(&cam);
    choose_camera();

    // The offscreen buffer size comes from the model and MuJoCo 2.2 cannot resize it later.
    m->vis.global.offwidth = setup.width;
    m->vis.global.offheight = setup.height;
    if (setup.quality == "fast") m->vis.quality.offsamples = 0;
    if (setup.quality == "high") m->vis.quality.offsamples = 8;

    gl = make_gl_context(setup.backend, setup.width, setup.height);
    const int fontscale = setup.height >= 1000  ? mjFONTSCALE_200
                          : setup.height >= 640 ? mjFONTSCALE_150
                                                : mjFONTSCALE_100;
    rcon = std::make_unique<RenderContext>(m, fontscale);
    mjr_setBuffer(mjFB_OFFSCREEN, &rcon->con);
    if (rcon->con.currentBuffer != mjFB_OFFSCREEN || !rcon->con.offFBO) {
      throw RunError(std::string("video.backend ") + setup.backend +
                     ": the OpenGL context has no offscreen framebuffer support");
    }
    viewport = mjr_maxViewport(&rcon->con);
    if (viewport.width != setup.width || viewport.height != setup.height) {
      throw RunError(std::string("video.backend ") + setup.backend + ": offscreen buffer is " +
                     std::to_string(viewport.width) + "x" + std::to_string(viewport.height) +
                     ", not the requested " + std::to_string(setup.width) + "x" +
                     std::to_string(setup.height));
    }
    vscn = std::make_unique<VisScene>(m, m->ngeom + 64 + static_cast<int>(kTraceLength));
    if (setup.quality == "fast") {
      vscn->scn.flags[mjRND_SHADOW] = 0;
      vscn->scn.flags[mjRND_REFLECTION] = 0;
    }
    bottom_up.resize(static_cast<size_t>(setup.width) * setup.height * 3);
  }

  std::vector<std::string> camera_names() const {
    std::vector<std::string> names;
    for (int i = 0; i < model->ncam; ++i)
      names.emplace_back(mj_id2name(model.get(), mjOBJ_CAMERA, i));
    names.emplace_back(kTrackingCamera);
    names.emplace_back(kFreeCamera);
    return names;
  }

  void choose_camera() {
    const mjModel* m = model.get();
    const std::string& name = setup.camera;
    const int id = mj_name2id(m, mjOBJ_CAMERA, name.c_str());
    if (id >= 0) {
      cam.type = mjCAMERA_FIXED;
      cam.fixedcamid = id;
    } else if (name == kTrackingCamera) {
      cam.type = mjCAMERA_TRACKING;
      cam.trackbodyid = ee_body;
      cam.distance = 1.6;
      cam.azimuth = 90;  // from -y, looking along +y: the side view
      cam.elevation = -20;
    } else if (name == kFreeCamera) {
      mjv_defaultFreeCamera(m, &cam);
    } else {
      std::string list;
      for (const std::string& n : camera_names()) list += (list.empty() ? "" : " | ") + n;
      throw InputError("video.camera: error: unknown camera '" + name + "' in " +
                       setup.model.filename().string() + " (expected " + list + ")");
    }
  }

  void pose(const Sample& s) {
    mjModel* m = model.get();
    mjData* d = data.get();
    if (setup.pose == RenderSetup::Pose::arm) {
      if (s.q.empty())
        throw RunError("video: the sample at t = " + std::to_string(s.t) +
                       " s has no joint positions to pose the arm");
      if (static_cast<int>(s.q.size()) > m->njnt) {
        throw RunError("video: sample has " + std::to_string(s.q.size()) +
                       " joint positions, the scene " + std::to_string(m->njnt) + " joints");
      }
      for (size_t j = 0; j < s.q.size(); ++j) d->qpos[m->jnt_qposadr[j]] = s.q[j];
    } else {
      const int n = std::min<int>(static_cast<int>(s.z.size()) / 2, m->njnt);
      for (int j = 0; j < n; ++j) d->qpos[m->jnt_qposadr[j]] = s.z[j];
    }
    // Positions, centres of mass (tracking camera) and cameras/lights: all a frame needs.
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_camlight(m, d);
  }

  // Task axes given in a body's frame become world directions (at the start pose).
  void rotate_axes_to_frame() {
    for (const std::string& name : setup.axes_frame_bodies) {
      const int id = mj_name2id(model.get(), mjOBJ_BODY, name.c_str());
      if (id < 0) continue;
      const mjtNum* R = data->xmat + 9 * id;  // row-major, columns = body axes in world
      for (std::array<double, 3>& a : setup.task_axes) {
        const std::array<double, 3> b = a;
        for (int r = 0; r < 3; ++r)
          a[r] = R[3 * r] * b[0] + R[3 * r + 1] * b[1] + R[3 * r + 2] * b[2];
      }
      return;
    }
  }

  std::array<double, 3> ee_pos() const {
    const mjtNum* p = data->xpos + 3 * ee_body;
    return {p[0], p[1], p[2]};
  }

  // |sum_i v_i axis_i|: the size of a task-space vector's part along the drawn axes.
  double force_norm(const Vec& v) const {
    const std::array<double, 3> p = task_point({0.0, 0.0, 0.0}, v);
    return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  }

  // ee_start + sum_i v_i axis_i over the drawn task axes.
  std::array<double, 3> task_point(const std::array<double, 3>& base, const Vec& v) const {
    std::array<double, 3> p = base;
    const size_t n = std::min<size_t>(setup.task_axes.size(), static_cast<size_t>(v.size()));
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) p[k] += v[static_cast<Eigen::Index>(i)] * setup.task_axes[i][k];
    }
    return p;
  }

  mjvGeom* new_geom() {
    mjvScene& scn = vscn->scn;
    if (scn.ngeom >= scn.maxgeom) return nullptr;
    mjvGeom* g = scn.geoms + scn.ngeom++;
    return g;
  }

  void add_sphere(const std::array<double, 3>& p, double r, const float rgba[4]) {
    mjvGeom* g = new_geom();
    if (!g) return;
    const mjtNum size[3] = {r, r, r};
    const mjtNum pos[3] = {p[0], p[1], p[2]};
    mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, rgba);
    g->category = mjCAT_DECOR;
  }

  void add_connector(int type, double width, const std::array<double, 3>& a,
                     const std::array<double, 3>& b, const float rgba[4]) {
    mjvGeom* g = new_geom();
    if (!g) return;
    mjv_initGeom(g, type, nullptr, nullptr, nullptr, rgba);
    mjv_makeConnector(g, type, width, a[0], a[1], a[2], b[0], b[1], b[2]);
    g->category = mjCAT_DECOR;
  }

  // The arrows' scale and the strip chart's range, fixed at the first frame for the whole video.
  void fix_scales(const Sample& s) {
    const double peak = std::max({kArrowFloor, norm(s.u_h_nominal), norm(s.u_h), norm(s.u_r)});
    newton_per_metre = setup.force_scale > 0 ? setup.force_scale : peak / kArrowLength;
    chart = std::make_unique<StripChart>(setup.width, setup.height, setup.duration, 1.2 * peak);
  }

  // A point kArrowsForward from the handle towards the camera, so the arm never hides the
  // arrows (decor geoms are depth-tested like the rest of the scene).
  std::array<double, 3> in_front_of(const std::array<double, 3>& p) const {
    const mjvGLCamera* c = vscn->scn.camera;
    double d[3], len = 0;
    for (int k = 0; k < 3; ++k) {
      d[k] = 0.5 * (c[0].pos[k] + c[1].pos[k]) - p[k];
      len += d[k] * d[k];
    }
    len = std::sqrt(len);
    std::array<double, 3> q = p;
    if (len > 2 * kArrowsForward)
      for (int k = 0; k < 3; ++k) q[k] += kArrowsForward * d[k] / len;
    return q;
  }

  void add_arrow(const std::array<double, 3>& from, const Vec& f, double z_offset,
                 const float rgba[4]) {
    std::array<double, 3> a = in_front_of(from);
    a[2] += z_offset;
    const Vec len = f / newton_per_metre;
    if (force_norm(len) < 0.01) return;  // under 1 cm: nothing to draw
    add_connector(mjGEOM_ARROW, 0.02, a, task_point(a, len), rgba);
  }

  void add_overlay_geoms(const Sample& s) {
    const std::array<double, 3> ee = ee_pos();
    // Trace: the path over the last frames, more transparent the older it is; at most
    // kTraceSegments line geoms (each geom costs a draw in every render pass).
    trace.push_back(ee);
    if (trace.size() > kTraceLength) trace.pop_front();
    const size_t stride = (kTraceLength + kTraceSegments - 1) / kTraceSegments;
    for (size_t end = trace.size() - 1; end > 0;) {
      const size_t begin = end >= stride ? end - stride : 0;
      const float age = static_cast<float>(trace.size() - 1 - end) / kTraceLength;
      const float rgba[4] = {kTraceRgb[0], kTraceRgb[1], kTraceRgb[2], 0.9f * (1.0f - age)};
      add_connector(mjGEOM_LINE, 3, trace[begin], trace[end], rgba);
      end = begin;
    }
    // Markers for the references on the task axes: those in force at the sample when the loop
    // reports them (a moving human target, a changing alpha), else the ones at t = 0.
    const bool from_sample = s.ref_h.size() > 0;
    add_sphere(task_point(ee_start, from_sample ? s.ref_h : setup.ref_h), 0.03, kHumanRgba);
    // A moving robot target comes with every sample (Sample::ref_r; empty otherwise).
    add_sphere(task_point(ee_start, s.ref_r.size() ? s.ref_r : setup.ref_r), 0.03, kRobotRgba);
    const Vec& shared = from_sample ? s.shared_ref : setup.shared_ref;
    if (shared.size()) add_sphere(task_point(ee_start, shared), 0.035, kSharedRgba);
    if (s.refh_est.size()) add_sphere(task_point(ee_start, s.refh_est), 0.022, kEstimateRgba);
    // Arrows: the measured human force above the handle, the robot's effort below it.
    add_arrow(ee, s.f_meas, 0.05, kHumanRgba);
    add_arrow(ee, s.u_r, -0.05, kRobotRgba);
  }

  void draw_text(const Sample& s) {
    const char* ctrl = to_string(s.active);
    // 1 DOF: the signed value; more: the size of the force along the drawn (position) axes, so
    // torques about rotation axes (N m) are not mixed into a number in N.
    const double fh = s.f_meas.size() == 1 ? s.f_meas[0] : force_norm(s.f_meas);
    const double ur = s.u_r.size() == 1 ? s.u_r[0] : force_norm(s.u_r);
    char labels[256], values[256];
    if (setup.height < kFullTextHeight) {
      // Small pictures: one line, so the text leaves the scene visible.
      std::snprintf(labels, sizeof labels, "%.2f s  %s  alpha %.2f", s.t, ctrl, s.alpha);
      mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels, nullptr, &rcon->con);
      return;
    }
    std::snprintf(labels, sizeof labels, "time\ncontroller\nalpha\nhuman force\nrobot effort");
    std::snprintf(values, sizeof values, "%.2f s\n%s%s\n%.3f\n%.1f N\n%.1f N", s.t,
                  setup.switching ? "switching: " : "", ctrl, s.alpha, fh, ur);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels, values, &rcon->con);
    char legend[256];
    std::snprintf(legend, sizeof legend,
                  "red: human (force, ref)\nblue: robot (effort, ref)%s%s\n"
                  "arrows: 10 cm = %.3g N",
                  setup.shared_ref.size() || setup.switching ? "\ngreen: shared ref" : "",
                  s.refh_est.size() ? "\norange: robot's estimate of the human ref" : "",
                  0.1 * newton_per_metre);
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMRIGHT, viewport, legend, nullptr, &rcon->con);
    // The strip chart's caption, just above its panel (drawn after the read-back).
    char caption[128];
    std::snprintf(caption, sizeof caption, "u_h red, u_r blue: +-%.3g N%s, 0-%.3g s",
                  chart->force_range(), chart->alpha_shown() ? "; alpha green: 0-1" : "",
                  setup.duration);
    const int line = rcon->con.charHeight + 8;
    const mjrRect above{chart->x(), setup.height - chart->y() + 2, chart->w(), line};
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, above, caption, nullptr, &rcon->con);
  }

  void render(const Sample& s, bool overlays, uint8_t* rgb_bottom_up) {
    pose(s);
    if (!have_start) {
      ee_start = ee_pos();
      rotate_axes_to_frame();
      have_start = true;
    }
    mjv_updateScene(model.get(), data.get(), &opt, nullptr, &cam, mjCAT_ALL, &vscn->scn);
    if (overlays && !chart) fix_scales(s);
    if (overlays) {
      chart->add(s.t, s.u_h.size() == 1 ? s.u_h[0] : force_norm(s.u_h),
                 s.u_r.size() == 1 ? s.u_r[0] : force_norm(s.u_r), s.alpha);
      add_overlay_geoms(s);
    }
    mjr_render(viewport, &vscn->scn, &rcon->con);
    if (overlays) draw_text(s);
    mjr_readPixels(rgb_bottom_up, nullptr, viewport, &rcon->con);
  }
};

SceneRenderer::SceneRenderer(const RenderSetup& setup) : impl_(std::make_unique<Impl>(setup)) {}
SceneRenderer::~SceneRenderer() = default;
int SceneRenderer::width() const { return impl_->setup.width; }
int SceneRenderer::height() const { return impl_->setup.height; }
std::vector<std::string> SceneRenderer::cameras() const { return impl_->camera_names(); }

void SceneRenderer::render(const Sample& s, uint8_t* rgb) {
  impl_->render(s, true, impl_->bottom_up.data());
  flip_rows(impl_->bottom_up.data(), rgb, width(), height());
  impl_->chart->draw(rgb);
}

void SceneRenderer::render_bare(const Sample& s, uint8_t* rgb_bottom_up) {
  impl_->render(s, false, rgb_bottom_up);
}

}  // namespace phrisim
