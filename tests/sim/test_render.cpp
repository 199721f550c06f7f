// One frame of the pick-and-place scene rendered offscreen with MuJoCo's segmentation rendering
// (mjRND_SEGMENT, mjRND_IDCOLOR: each pixel names its geom), run under `xvfb-run -a` (ctest label
// sim; not in the ASan job: Mesa and GLFW report leaks). Every pixel of a geom must fall inside
// that geom's bounding box projected with the camera's own intrinsics and extrinsics (render.hpp's
// pinhole model, computed independently of MuJoCo's OpenGL camera), and the robot and the box must
// each appear. A camera pointed away, or a projection with another camera than the one rendered,
// fails the same check. Also: the PNG encoder's file inflates back to the pixels.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include "render.hpp"
#include "simulator.hpp"

#include <segue/task/task.hpp>

#include <mujoco/mujoco.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>

using namespace segue;

namespace {

struct Group {
   long pixels = 0;  // pixels showing one of its geoms
   long outside = 0; // of them, outside that geom's projected bounding box
};

struct Segmentation {
   Group robot, box, fixtures;
   long  background = 0;
   bool  passes() const {
       return robot.pixels >= 50 && box.pixels >= 50 && robot.outside == 0 && box.outside == 0 &&
              fixtures.outside == 0;
   }
};

// The pixel rectangle [u0, u1] × [v0, v1] holding the projection of geom g's bounding box (its 8
// corners in the world, from geom_xpos and geom_xmat): a convex body in front of the camera
// projects inside the projection's hull of any box around it.
std::array<double, 4> projected_box(
    const mjModel *m, const mjData *d, int g, const sim::CameraPose &pose, int width, int height) {
   const double *s = m->geom_size + 3 * g;
   double        half[3] = {s[0], s[1], s[2]};
   switch (m->geom_type[g]) {
   case mjGEOM_SPHERE:
      half[1] = half[2] = s[0];
      break;
   case mjGEOM_CAPSULE:
      half[1] = s[0];
      half[2] = s[1] + s[0];
      break;
   case mjGEOM_CYLINDER:
      half[1] = s[0];
      half[2] = s[1];
      break;
   default:
      break;
   }
   std::array<double, 4> box{INFINITY, INFINITY, -INFINITY, -INFINITY};
   for (int corner = 0; corner < 8; ++corner) {
      const double local[3] = {(corner & 1 ? 1 : -1) * half[0], (corner & 2 ? 1 : -1) * half[1],
                               (corner & 4 ? 1 : -1) * half[2]};
      std::array<double, 3> world{};
      for (int i = 0; i < 3; ++i) {
         world[std::size_t(i)] = d->geom_xpos[3 * g + i];
         for (int k = 0; k < 3; ++k)
            world[std::size_t(i)] += d->geom_xmat[9 * g + 3 * i + k] * local[k];
      }
      double     depth = 0.0;
      const auto uv = sim::project(pose, width, height, world, &depth);
      if (!(depth > 0.0)) // behind the camera: nothing of it can be seen, an empty box
         return {INFINITY, INFINITY, -INFINITY, -INFINITY};
      box = {std::min(box[0], uv[0]), std::min(box[1], uv[1]), std::max(box[2], uv[0]),
             std::max(box[3], uv[1])};
   }
   return box;
}

// Each pixel's geom (segmentation ids) against that geom's projected bounding box, with `pose` the
// camera the projection assumes; one pixel of slack for rasterisation.
Segmentation check(const mjModel                    *m,
                   const mjData                     *d,
                   const sim::Renderer              &renderer,
                   const std::vector<unsigned char> &rgb,
                   const sim::CameraPose            &pose,
                   int                               box_body,
                   const std::vector<int>           &fixture_bodies) {
   const int                          w = renderer.width(), h = renderer.height();
   std::vector<std::array<double, 4>> boxes(std::size_t(m->ngeom));
   for (int g = 0; g < m->ngeom; ++g)
      boxes[std::size_t(g)] = projected_box(m, d, g, pose, w, h);
   Segmentation out;
   for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
         const int g = renderer.geom_of_pixel(rgb.data() + 3 * (std::size_t(v) * w + u));
         if (g < 0) {
            ++out.background;
            continue;
         }
         const int body = m->geom_bodyid[g];
         Group    &group =
             body == box_body ? out.box
                : std::find(fixture_bodies.begin(), fixture_bodies.end(), body) != fixture_bodies.end()
                    ? out.fixtures
                    : out.robot;
         ++group.pixels;
         const auto  &b = boxes[std::size_t(g)];
         const double cu = u + 0.5, cv = v + 0.5;
         if (cu < b[0] - 1.0 || cu > b[2] + 1.0 || cv < b[1] - 1.0 || cv > b[3] + 1.0)
            ++group.outside;
      }
   return out;
}

struct Scene {
   task::Task                                  task;
   sim::ModelPointer                           model;
   std::unique_ptr<mjData, void (*)(mjData *)> data{nullptr, mj_deleteData};
   int                                         box = -1;
   std::vector<int>                            fixtures;
};

// The pick-and-place scene at /execution/q0 with a mid-reach arm pose: the arm's joints moved
// half-way to (−0.6, 0.5, 0.5, 0.3) rad, so that the frame is not the initial one only.
Scene make_scene() {
   Scene s{task::load_task(std::string(SEGUE_SAMPLES_DIR) + "/pick_and_place/sim_generated.json"),
           {},
           {nullptr, mj_deleteData},
           -1,
           {}};
   s.model = sim::compile_mjcf(sim::task_mjcf(s.task), "test");
   mjModel *m = s.model.get();
   s.data.reset(mj_makeData(m));
   const auto  &joints = s.task.robot->joint_names();
   const auto  &q0 = s.task.manifest.execution.q0;
   const double offsets[4] = {-0.3, 0.25, 0.25, 0.15};
   for (std::size_t j = 0; j < joints.size(); ++j) {
      const int id = mj_name2id(m, mjOBJ_JOINT, joints[j].c_str());
      REQUIRE(id >= 0);
      s.data->qpos[m->jnt_qposadr[id]] = q0[long(j)] + (j < 4 ? offsets[j] : 0.0);
   }
   mj_forward(m, s.data.get());
   s.box = mj_name2id(m, mjOBJ_BODY, "box");
   REQUIRE(s.box > 0);
   for (const auto &b : s.task.manifest.simulation->bodies)
      if (b.fixed)
         s.fixtures.push_back(mj_name2id(m, mjOBJ_BODY, b.name.c_str()));
   return s;
}

} // namespace

TEST_CASE("render: the robot and the box appear inside their projected bounding boxes") {
   Scene                 s = make_scene();
   mjModel              *m = s.model.get();
   sim::GlContext        gl; // needs a display: xvfb-run -a
   const int             w = 320, h = 240;
   sim::Renderer         renderer(gl, m, w, h, 0);
   std::vector<double>   state(s.data->qpos, s.data->qpos + m->nq);
   const sim::CameraPose pose = sim::frame_camera(m, {state}, {}, w, h);
   const auto            rgb = renderer.render(s.data.get(), pose, true);
   const Segmentation    seg = check(m, s.data.get(), renderer, rgb, pose, s.box, s.fixtures);
   if (const char *dump = std::getenv("SEGUE_RENDER_TEST_DUMP")) { // a folder: look at the frames
      std::ofstream(std::string(dump) + "/segmentation.png", std::ios::binary)
          << sim::encode_png(rgb, w, h);
      std::ofstream(std::string(dump) + "/frame.png", std::ios::binary)
          << sim::encode_png(renderer.render(s.data.get(), pose, false), w, h);
   }
   INFO("robot " << seg.robot.pixels << " px (" << seg.robot.outside << " outside), box "
                 << seg.box.pixels << " px (" << seg.box.outside << " outside), fixtures "
                 << seg.fixtures.pixels << " px (" << seg.fixtures.outside << " outside)");
   CHECK(seg.robot.pixels >= 500);
   CHECK(seg.box.pixels >= 200);
   CHECK(seg.fixtures.pixels > 0);
   CHECK(seg.robot.outside == 0);
   CHECK(seg.box.outside == 0);
   CHECK(seg.fixtures.outside == 0);
   CHECK(seg.passes());

   SECTION("the camera pointed away: nothing appears, the check fails") {
      sim::CameraPose away = pose;
      away.elevation = 90.0; // from the same place, looking away from the plane (+z)
      away.lookat = {pose.lookat[0], pose.lookat[1], pose.lookat[2] + 2.0 * pose.distance};
      const auto         other = renderer.render(s.data.get(), away, true);
      const Segmentation bad = check(m, s.data.get(), renderer, other, away, s.box, s.fixtures);
      CHECK(bad.robot.pixels == 0);
      CHECK(bad.box.pixels == 0);
      CHECK_FALSE(bad.passes());
   }
   SECTION("projected with another camera than the one rendered: pixels outside, the check fails") {
      sim::CameraPose shifted = pose;
      shifted.lookat[0] += 0.1; // 10 cm to the right
      const Segmentation bad = check(m, s.data.get(), renderer, rgb, shifted, s.box, s.fixtures);
      CHECK(bad.robot.outside + bad.box.outside > 0);
      CHECK_FALSE(bad.passes());
   }
}

TEST_CASE("render: a frame as PNG inflates back to its pixels") {
   const int                  w = 37, h = 5;
   std::vector<unsigned char> rgb(std::size_t(w * h * 3));
   for (std::size_t i = 0; i < rgb.size(); ++i)
      rgb[i] = static_cast<unsigned char>((i * 7) % 251);
   const std::string png = sim::encode_png(rgb, w, h);
   REQUIRE(png.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
   const auto u32 = [&](std::size_t at) {
      return (std::uint32_t(std::uint8_t(png[at])) << 24) |
             (std::uint32_t(std::uint8_t(png[at + 1])) << 16) |
             (std::uint32_t(std::uint8_t(png[at + 2])) << 8) |
             std::uint32_t(std::uint8_t(png[at + 3]));
   };
   // The chunks: IHDR (13 bytes), IDAT, IEND, each CRC-32 over type and data.
   std::size_t at = 8;
   std::string idat, types;
   while (at < png.size()) {
      const std::uint32_t length = u32(at);
      const std::string   type = png.substr(at + 4, 4);
      const std::string   data = png.substr(at + 8, length);
      const auto          crc = crc32(crc32(0L, Z_NULL, 0),
                                      reinterpret_cast<const Bytef *>(png.data() + at + 4), length + 4);
      CHECK(u32(at + 8 + length) == std::uint32_t(crc));
      if (type == "IHDR") {
         CHECK(u32(at + 8) == std::uint32_t(w));
         CHECK(u32(at + 12) == std::uint32_t(h));
         CHECK(data.substr(8) == std::string("\x08\x02\x00\x00\x00", 5));
      }
      if (type == "IDAT")
         idat += data;
      types += type;
      at += 12 + length;
   }
   CHECK(types == "IHDRIDATIEND");
   std::string raw(std::size_t((w * 3 + 1) * h), '\0');
   uLongf      size = uLongf(raw.size());
   REQUIRE(uncompress(reinterpret_cast<Bytef *>(raw.data()), &size,
                      reinterpret_cast<const Bytef *>(idat.data()), uLong(idat.size())) == Z_OK);
   REQUIRE(size == raw.size());
   for (int y = 0; y < h; ++y) {
      CHECK(raw[std::size_t(y * (w * 3 + 1))] == '\0');
      CHECK(std::equal(rgb.begin() + y * w * 3, rgb.begin() + (y + 1) * w * 3,
                       reinterpret_cast<const unsigned char *>(raw.data()) + y * (w * 3 + 1) + 1));
   }
}
