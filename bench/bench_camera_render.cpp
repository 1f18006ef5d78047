// Per-frame cost of the camera path's renderer (SceneRenderer on headless GL) for each visual
// quality and image size: median and p90 over a moving arm, after a warm-up frame, on the
// physics model's own geometry and (at the node's default quality) on robosuite's look where
// scripts/fetch_robosuite_assets.sh made it. The table on stdout, one JSON line a row on stderr
// (json_line.hpp).
//   cmake --build <build> --target bench_camera_render && <build>/bench/bench_camera_render
//   [frames]
// MUJOCO_GL=egl|osmesa picks the GL back end (default: EGL, then OSMesa).

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "json_line.hpp"
#include "openral_sim/offscreen_gl.hpp"
#include "openral_sim/scene_renderer.hpp"

namespace
{

struct Quality
{
  const char * name;
  openral::sim::RenderQuality q;
};

double quantile(std::vector<double> v, double q)
{
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char ** argv)
{
  const int frames = argc > 1 ? std::max(5, std::atoi(argv[1])) : 40;
  struct Scene
  {
    const char * name;
    std::string path;
    bool every_quality;
  };
  std::vector<Scene> scenes{
      {"primitive", OPENRAL_SOURCE_DIR "/sim_backend/models/panda_mobile.xml", true}};
  const std::string look = OPENRAL_SOURCE_DIR "/.deps/robosuite-look/panda_mobile_look.xml";
  if (std::FILE * f = std::fopen(look.c_str(), "r")) {
    std::fclose(f);
    scenes.push_back({"robosuite", look, false});
  }
  const Quality qualities[] = {{"model default (shadow 4096, 4x MSAA)", {-1, -1}},
                               {"shadow 512, no MSAA", {512, 0}},
                               {"no shadow, no MSAA (node default)", {0, 0}}};
  const int sizes[][2] = {{128, 128}, {224, 224}, {640, 480}};
  auto gl = openral::sim::make_offscreen_gl("", 640, 480);
  std::printf("# %s\n", gl->describe().c_str());
  std::printf("%-10s %-40s %-9s %9s %9s\n", "scene", "quality", "size", "med ms", "p90 ms");
  for (const Scene & scene : scenes)
    for (const Quality & quality : qualities) {
      if (!scene.every_quality && quality.q.shadow_size != 0) continue;
      openral::sim::SceneRenderer renderer(scene.path, 640, 480, quality.q);
      const mjModel & m = renderer.model();
      const int home = mj_name2id(&m, mjOBJ_KEY, "home");
      std::vector<double> qpos(m.key_qpos + home * m.nq, m.key_qpos + (home + 1) * m.nq);
      const int cam = renderer.camera_id("robot0_agentview_left");
      for (const auto & s : sizes) {
        std::vector<std::uint8_t> rgb(static_cast<std::size_t>(s[0] * s[1] * 3));
        std::vector<double> ms;
        for (int i = 0; i <= frames; ++i) {
          qpos[3] = 0.5 * std::sin(0.1 * i);  // panda_joint1 swings: every frame differs
          const auto t0 = std::chrono::steady_clock::now();
          renderer.render(qpos.data(), cam, s[0], s[1], rgb.data(), nullptr);
          const double t =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count();
          if (i > 0) ms.push_back(t);  // frame 0 warms up the shaders
        }
        const double med = quantile(ms, 0.5);
        const double p90 = quantile(ms, 0.9);
        std::printf("%-10s %-40s %4dx%-4d %9.1f %9.1f\n", scene.name, quality.name, s[0], s[1], med,
                    p90);
        openral::bench::JsonLine()
            .add("scene", scene.name)
            .add("quality", quality.name)
            .add("shadow_size", quality.q.shadow_size)
            .add("multisamples", quality.q.multisamples)
            .add("width", s[0])
            .add("height", s[1])
            .add("median_ms", med)
            .add("p90_ms", p90)
            .add("frames", frames)
            .add("gl", gl->name())
            .print();
      }
    }
  std::printf(
      "reproduce: cmake --build build --target bench_camera_render && "
      "build/bench/bench_camera_render %d\n",
      frames);
  return 0;
}
