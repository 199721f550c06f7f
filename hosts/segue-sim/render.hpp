// Pictures of a simulation run (docs/simulation.md, "Pictures"): MuJoCo's offscreen renderer in a
// hidden GLFW window's OpenGL context, the camera that frames the robot and the scene, frames at
// chosen phases (or times) of the run, PNG files.
//
// Rendering needs a display (an X server: under tests `xvfb-run -a`); GlContext throws
// RenderUnavailable when there is none, and the caller decides (segue-sim: a one-line warning and
// no frames, or exit 2 when the manifest asked for frames with /simulation/render).
#pragma once

#include "simulator.hpp"

#include <segue/task/simulation.hpp>

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

struct mjModel_;
struct mjData_;
struct mjvScene_;

namespace segue::sim {

// An 8-bit RGB PNG of `rgb` (rows top to bottom, 3 bytes per pixel): zlib's deflate, no filter.
std::string encode_png(const std::vector<unsigned char> &rgb, int width, int height);

// MuJoCo's free camera: it looks at `lookat` from `distance`, its direction given by azimuth
// (about the world's z axis) and elevation (above the x-y plane), both in degrees; `fovy` is the
// vertical field of view [deg].
struct CameraPose {
   std::array<double, 3> lookat{};
   double                distance = 1.0, azimuth = 90.0, elevation = -45.0, fovy = 45.0;
};

// The camera's frame in the world (MuJoCo's convention for a free camera): its position, the
// direction it looks along, and its up and right axes (unit vectors).
struct CameraFrame {
   std::array<double, 3> position{}, forward{}, up{}, right{};
};
CameraFrame camera_frame(const CameraPose &pose);

// A world point's pixel (column u from the left, row v from the top, both continuous: pixel (i, j)
// covers [i, i + 1) × [j, j + 1)) seen by a pinhole camera of `pose` in a width × height image:
// focal length (height / 2) / tan(fovy / 2) in pixels, square pixels, the principal point at the
// centre. `depth` receives the point's distance along the camera's forward axis (≤ 0: behind).
std::array<double, 2> project(const CameraPose            &pose,
                              int                          width,
                              int                          height,
                              const std::array<double, 3> &point,
                              double                      *depth = nullptr);

// /simulation/render/camera with its absent fields filled in: the default looks at the centre of
// the box that holds every geom (its bounding sphere) in every state of `states` (qpos rows, nq
// each), from +z straight at the plane for a planar robot (gravity along −y: azimuth 90, elevation
// −90, y up in the picture), from azimuth 135, elevation −25 for a z-up scene, at the distance that
// fits that box in the picture with a 10 % margin.
CameraPose frame_camera(const mjModel_                         *model,
                        const std::vector<std::vector<double>> &states,
                        const task::SimulationCamera           &camera,
                        int                                     width,
                        int                                     height);

class RenderUnavailable : public std::runtime_error {
 public:
   using std::runtime_error::runtime_error;
};

// GLFW initialised and a hidden window whose OpenGL context is current: one per process at a time.
// Throws RenderUnavailable with GLFW's reason when there is no display or no OpenGL.
class GlContext {
 public:
   GlContext();
   ~GlContext();
   GlContext(const GlContext &) = delete;
   GlContext &operator=(const GlContext &) = delete;

 private:
   void *window_ = nullptr;
};

// MuJoCo's scene and offscreen rendering context for one model, width × height pixels.
// `multisamples` 0 for segmentation (an averaged edge pixel would be a wrong id). The model's
// offscreen size and free camera's field of view are set on `model`.
class Renderer {
 public:
   Renderer(const GlContext &context, mjModel_ *model, int width, int height, int multisamples);
   ~Renderer();
   Renderer(const Renderer &) = delete;
   Renderer &operator=(const Renderer &) = delete;

   // Renders `data` (its kinematics computed: mj_forward) seen from `pose`. Returns RGB rows top to
   // bottom. `segmentation`: MuJoCo's segmentation rendering with id colours (mjRND_SEGMENT,
   // mjRND_IDCOLOR): each pixel is r + 256 g + 65536 b = 1 + the index of its geom in scene()
   // (0: background).
   std::vector<unsigned char> render(mjData_ *data, const CameraPose &pose, bool segmentation);
   const mjvScene_           &scene() const;

   // The MuJoCo geom id a segmentation pixel shows, −1 for the background or a decoration.
   int geom_of_pixel(const unsigned char *rgb) const;

   int width() const { return width_; }
   int height() const { return height_; }

 private:
   struct State;
   std::unique_ptr<State> state_;
   mjModel_              *model_;
   int                    width_, height_;
};

// The frames of /simulation/render (its defaults when the manifest has none) rendered from
// out.states into out.frames, in step order: a phase's frame is the state at the first control
// step whose phase reached it (the final state if none did), a time's the state at the step
// nearest it (at most the last). One camera for all (frame_camera over every state of the run).
void render_frames(const GlContext &context, const task::Task &task, SimulationOutcome &out);

} // namespace segue::sim
