// Pictures of a simulation run (render.hpp).
#include "render.hpp"

#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>

namespace segue::sim {
namespace {

constexpr double pi = 3.14159265358979323846;

void put_u32(std::string &out, std::uint32_t v) {
   for (int shift = 24; shift >= 0; shift -= 8)
      out.push_back(char((v >> shift) & 0xFFu));
}

// One PNG chunk: length, type, data, CRC-32 of type and data.
void chunk(std::string &out, const char *type, const std::string &data) {
   put_u32(out, std::uint32_t(data.size()));
   const std::string body = std::string(type, 4) + data;
   out += body;
   const auto crc =
       crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef *>(body.data()), uInt(body.size()));
   put_u32(out, std::uint32_t(crc));
}

std::array<double, 3> sub(const std::array<double, 3> &a, const std::array<double, 3> &b) {
   return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double dot(const std::array<double, 3> &a, const std::array<double, 3> &b) {
   return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// GLFW reports errors through a callback: the last one, for RenderUnavailable's message.
std::string     last_glfw_error;
extern "C" void remember_glfw_error(int, const char *description) {
   last_glfw_error = description ? description : "unknown error";
}

} // namespace

std::string encode_png(const std::vector<unsigned char> &rgb, int width, int height) {
   const std::size_t row = std::size_t(width) * 3;
   std::string       raw;
   raw.reserve((row + 1) * std::size_t(height));
   for (int y = 0; y < height; ++y) {
      raw.push_back('\0'); // filter type 0: none
      raw.append(reinterpret_cast<const char *>(rgb.data()) + std::size_t(y) * row, row);
   }
   uLongf      size = compressBound(uLong(raw.size()));
   std::string deflated(size, '\0');
   if (compress2(reinterpret_cast<Bytef *>(deflated.data()), &size,
                 reinterpret_cast<const Bytef *>(raw.data()), uLong(raw.size()), 6) != Z_OK)
      throw std::runtime_error("zlib cannot compress the image");
   deflated.resize(size);
   std::string png("\x89PNG\r\n\x1a\n", 8);
   std::string header;
   put_u32(header, std::uint32_t(width));
   put_u32(header, std::uint32_t(height));
   header +=
       std::string("\x08\x02\x00\x00\x00", 5); // 8 bits, RGB, deflate, no filter, no interlace
   chunk(png, "IHDR", header);
   chunk(png, "IDAT", deflated);
   chunk(png, "IEND", "");
   return png;
}

CameraFrame camera_frame(const CameraPose &pose) {
   const double ca = std::cos(pose.azimuth * pi / 180.0), sa = std::sin(pose.azimuth * pi / 180.0);
   const double ce = std::cos(pose.elevation * pi / 180.0),
                se = std::sin(pose.elevation * pi / 180.0);
   CameraFrame f;
   f.forward = {ce * ca, ce * sa, se};
   f.up = {-se * ca, -se * sa, ce};
   // right = forward × up
   f.right = {f.forward[1] * f.up[2] - f.forward[2] * f.up[1],
              f.forward[2] * f.up[0] - f.forward[0] * f.up[2],
              f.forward[0] * f.up[1] - f.forward[1] * f.up[0]};
   for (int i = 0; i < 3; ++i)
      f.position[std::size_t(i)] =
          pose.lookat[std::size_t(i)] - pose.distance * f.forward[std::size_t(i)];
   return f;
}

std::array<double, 2> project(const CameraPose            &pose,
                              int                          width,
                              int                          height,
                              const std::array<double, 3> &point,
                              double                      *depth) {
   const CameraFrame f = camera_frame(pose);
   const auto        p = sub(point, f.position);
   const double      z = dot(p, f.forward);
   if (depth)
      *depth = z;
   const double focal = 0.5 * height / std::tan(0.5 * pose.fovy * pi / 180.0);
   return {0.5 * width + focal * dot(p, f.right) / z, 0.5 * height - focal * dot(p, f.up) / z};
}

CameraPose frame_camera(const mjModel                          *m,
                        const std::vector<std::vector<double>> &states,
                        const task::SimulationCamera           &camera,
                        int                                     width,
                        int                                     height) {
   std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
   std::unique_ptr<mjData, void (*)(mjData *)> data(mj_makeData(m), mj_deleteData);
   mjData                                     *d = data.get();
   for (const auto &qpos : states) {
      std::copy(qpos.begin(), qpos.end(), d->qpos);
      mj_kinematics(m, d);
      for (int g = 0; g < m->ngeom; ++g) {
         // What moves: the robot and the free objects; fixtures (tables, floors) are the
         // background, a 4 m floor would shrink the robot to a few pixels.
         if (m->geom_type[g] == mjGEOM_PLANE || m->body_weldid[m->geom_bodyid[g]] == 0)
            continue;
         const double r = m->geom_rbound[g];
         for (std::size_t i = 0; i < 3; ++i) {
            lo[i] = std::min(lo[i], d->geom_xpos[3 * g + int(i)] - r);
            hi[i] = std::max(hi[i], d->geom_xpos[3 * g + int(i)] + r);
         }
      }
   }
   if (!std::isfinite(lo[0]))
      lo = {-0.5, -0.5, -0.5}, hi = {0.5, 0.5, 0.5};
   const bool planar = m->opt.gravity[1] < 0.0 && m->opt.gravity[2] == 0.0;
   CameraPose pose;
   pose.fovy = camera.fovy;
   pose.azimuth = camera.azimuth.value_or(planar ? 90.0 : 135.0);
   pose.elevation = camera.elevation.value_or(planar ? -90.0 : -25.0);
   for (std::size_t i = 0; i < 3; ++i)
      pose.lookat[i] = camera.lookat ? (*camera.lookat)[i] : 0.5 * (lo[i] + hi[i]);
   if (camera.distance) {
      pose.distance = *camera.distance;
   } else {
      // Fit the box's bounding sphere (about `lookat`) in the narrower field of view; planar:
      // the box's face in the plane, in front of its depth.
      const double tan_v = std::tan(0.5 * pose.fovy * pi / 180.0);
      const double tan_h = tan_v * double(width) / double(height);
      if (planar && !camera.azimuth && !camera.elevation) {
         const double half_x = 0.5 * (hi[0] - lo[0]), half_y = 0.5 * (hi[1] - lo[1]);
         pose.distance = 1.1 * std::max(half_y / tan_v, half_x / tan_h) + 0.5 * (hi[2] - lo[2]);
      } else {
         double r2 = 0.0;
         for (std::size_t i = 0; i < 3; ++i) {
            const double e =
                std::max(std::abs(hi[i] - pose.lookat[i]), std::abs(lo[i] - pose.lookat[i]));
            r2 += e * e;
         }
         const double r = std::sqrt(r2);
         pose.distance = 1.1 * r / std::sin(std::atan(std::min(tan_v, tan_h)));
      }
   }
   return pose;
}

GlContext::GlContext() {
   glfwSetErrorCallback(remember_glfw_error);
   last_glfw_error.clear();
   if (glfwInit() != GLFW_TRUE)
      throw RenderUnavailable(fmt::format("cannot initialise GLFW ({})", last_glfw_error));
   glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
   glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_FALSE);
   GLFWwindow *window = glfwCreateWindow(64, 64, "segue-sim", nullptr, nullptr);
   if (!window) {
      const std::string why = last_glfw_error;
      glfwTerminate();
      throw RenderUnavailable(fmt::format("cannot open an OpenGL window ({})", why));
   }
   glfwMakeContextCurrent(window);
   window_ = window;
}

GlContext::~GlContext() {
   glfwDestroyWindow(static_cast<GLFWwindow *>(window_));
   glfwTerminate();
}

struct Renderer::State {
   mjvScene   scene;
   mjvOption  option;
   mjvCamera  camera;
   mjrContext context;
   bool       scene_made = false, context_made = false;
};

Renderer::Renderer(const GlContext &, mjModel *model, int width, int height, int multisamples)
    : state_(std::make_unique<State>()), model_(model), width_(width), height_(height) {
   model->vis.global.offwidth = width;
   model->vis.global.offheight = height;
   model->vis.quality.offsamples = multisamples;
   // No shadows: MuJoCo's 4096² shadow map per light costs most of a software-rendered frame
   // (Mesa's llvmpipe under Xvfb) and shows little in a head-on view.
   model->vis.quality.shadowsize = 0;
   mjv_defaultScene(&state_->scene);
   mjv_defaultOption(&state_->option);
   mjv_defaultCamera(&state_->camera);
   mjr_defaultContext(&state_->context);
   mjv_makeScene(model, &state_->scene, 2000);
   state_->scene_made = true;
   mjr_makeContext(model, &state_->context, mjFONTSCALE_100);
   state_->context_made = true;
   mjr_setBuffer(mjFB_OFFSCREEN, &state_->context);
   if (state_->context.currentBuffer != mjFB_OFFSCREEN) {
      mjr_freeContext(&state_->context); // no destructor for a half-made object
      mjv_freeScene(&state_->scene);
      throw RenderUnavailable("MuJoCo's offscreen buffer is not available in this OpenGL context");
   }
}

Renderer::~Renderer() {
   if (state_->context_made)
      mjr_freeContext(&state_->context);
   if (state_->scene_made)
      mjv_freeScene(&state_->scene);
}

const mjvScene &Renderer::scene() const {
   return state_->scene;
}

std::vector<unsigned char>
Renderer::render(mjData *data, const CameraPose &pose, bool segmentation) {
   auto &s = *state_;
   model_->vis.global.fovy = float(pose.fovy);
   s.camera.type = mjCAMERA_FREE;
   for (int i = 0; i < 3; ++i)
      s.camera.lookat[i] = pose.lookat[std::size_t(i)];
   s.camera.distance = pose.distance;
   s.camera.azimuth = pose.azimuth;
   s.camera.elevation = pose.elevation;
   mjv_updateScene(model_, data, &s.option, nullptr, &s.camera, mjCAT_ALL, &s.scene);
   s.scene.flags[mjRND_SHADOW] = 0;
   s.scene.flags[mjRND_SEGMENT] = segmentation ? 1 : 0;
   s.scene.flags[mjRND_IDCOLOR] = segmentation ? 1 : 0;
   const mjrRect viewport{0, 0, width_, height_};
   mjr_render(viewport, &s.scene, &s.context);
   const std::size_t          row = std::size_t(width_) * 3;
   std::vector<unsigned char> bottom_up(row * std::size_t(height_)), rgb(bottom_up.size());
   mjr_readPixels(bottom_up.data(), nullptr, viewport, &s.context);
   for (int y = 0; y < height_; ++y)
      std::memcpy(rgb.data() + std::size_t(y) * row,
                  bottom_up.data() + std::size_t(height_ - 1 - y) * row, row);
   return rgb;
}

int Renderer::geom_of_pixel(const unsigned char *rgb) const {
   const int id = int(rgb[0]) + 256 * int(rgb[1]) + 65536 * int(rgb[2]);
   if (id == 0)
      return -1;
   const auto &scene = state_->scene;
   for (int i = 0; i < scene.ngeom; ++i)
      if (scene.geoms[i].segid == id - 1)
         return scene.geoms[i].objtype == mjOBJ_GEOM ? scene.geoms[i].objid : -1;
   return -1;
}

void render_frames(const GlContext &context, const task::Task &task, SimulationOutcome &out) {
   const auto &spec =
       task.manifest.simulation ? task.manifest.simulation->render : task::SimulationRender{};
   const auto   model = compile_mjcf(out.mjcf, task.manifest.file);
   const auto  &phase = out.run.trajectory.phase;
   const int    completed = int(out.states.size()) - 1;
   const double dt = task.manifest.execution.dt;
   const auto   phase_at = [&](int step) {
      if (phase.size() == 0)
         return 0.0;
      return double(phase[std::min<long>(step, phase.size() - 1)]);
   };
   std::vector<Frame> frames;
   for (const double p : spec.phases) {
      int step = completed;
      for (int t = 0; t < completed && t < int(phase.size()); ++t)
         if (phase[t] >= p - 1e-9) {
            step = t;
            break;
         }
      const bool two = std::abs(p * 100.0 - std::round(p * 100.0)) < 1e-6;
      frames.push_back({fmt::format("frame_phase_{:.{}f}.png", p, two ? 2 : 4),
                        "phase",
                        p,
                        step,
                        step * dt,
                        phase_at(step),
                        {}});
   }
   for (const double time : spec.times) {
      const int  step = std::min(int(std::lround(time / dt)), completed);
      const bool two = std::abs(time * 100.0 - std::round(time * 100.0)) < 1e-6;
      frames.push_back({fmt::format("frame_time_{:.{}f}s.png", time, two ? 2 : 4),
                        "time",
                        time,
                        step,
                        step * dt,
                        phase_at(step),
                        {}});
   }
   std::stable_sort(frames.begin(), frames.end(),
                    [](const Frame &a, const Frame &b) { return a.step < b.step; });
   const CameraPose pose =
       frame_camera(model.get(), out.states, spec.camera, spec.width, spec.height);
   Renderer renderer(context, model.get(), spec.width, spec.height, 4);
   std::unique_ptr<mjData, void (*)(mjData *)> data(mj_makeData(model.get()), mj_deleteData);
   for (auto &f : frames) {
      const auto &qpos = out.states[std::size_t(f.step)];
      std::copy(qpos.begin(), qpos.end(), data->qpos);
      mj_forward(model.get(), data.get());
      f.png = encode_png(renderer.render(data.get(), pose, false), spec.width, spec.height);
   }
   out.frames = std::move(frames);
}

} // namespace segue::sim
