#include "openral_hal/node/camera_publisher.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <future>
#include <stdexcept>
#include <utility>

#include "openral_hal/config_error.hpp"
#include "openral_hal/node/dds_qos.hpp"
#include "openral_hal/node/stop_slice.hpp"
#include "openral_hal/ros_names.hpp"
#include "openral_msgs/topics.hpp"
#include "openral_sim/offscreen_gl.hpp"
#include "openral_sim/scene_renderer.hpp"
#include "sensor_msgs/msg/CameraInfo.h"
#include "sensor_msgs/msg/Image.h"

namespace openral::hal
{
namespace
{

char kRgb8[] = "rgb8";
char k32Fc1[] = "32FC1";
char kPlumbBob[] = "plumb_bob";

// Images are large: a reader that falls behind gets the newest two, and a write waits at most
// this long for a slow reliable reader before the frame counts skipped.
constexpr std::int32_t kImageDepth = 2;
constexpr dds_duration_t kImageMaxBlocking = DDS_MSECS(20);
constexpr int kRenderNice = 10;

dds_entity_t check(dds_entity_t e, const std::string & what)
{
  if (e < 0) throw std::runtime_error("DDS: cannot create " + what + ": " + dds_strretcode(e));
  return e;
}

}  // namespace

struct CameraPublisher::Camera
{
  PlannedCamera planned;
  int camera_id{-1};
  std::string frame_id;
  std::vector<std::uint8_t> rgb;
  std::vector<float> depth;
  std::array<double, 5> distortion{};
  sensor_msgs_msg_dds__CameraInfo_ info{};
  dds_entity_t image_writer{0};
  dds_entity_t info_writer{0};
  dds_entity_t depth_writer{0};
};

CameraPublisher::CameraPublisher(const std::filesystem::path & model_path,
                                 std::vector<PlannedCamera> plan, const CameraRender & render,
                                 CameraFeed & feed)
    : feed_(feed)
{
  for (const PlannedCamera & p : plan) {
    auto c = std::make_unique<Camera>();
    c->planned = p;
    c->frame_id = p.spec.mjcf_camera + "_optical_frame";
    const std::size_t pixels =
        static_cast<std::size_t>(p.spec.width) * static_cast<std::size_t>(p.spec.height);
    c->rgb.resize(pixels * 3U);
    if (p.spec.depth) c->depth.resize(pixels);
    cameras_.push_back(std::move(c));
  }
  std::promise<void> ready;
  std::future<void> started = ready.get_future();
  thread_ = std::thread([this, model_path, render, ready = std::move(ready)]() mutable {
    pthread_setname_np(pthread_self(), "hal_camera");
    // The GL context is current on this thread only: everything GL is made, used and freed here.
    // Nice 10 (this thread, and the rasteriser threads it starts): on a busy host CFS gives the
    // tick and DDS threads the CPU first, and a late frame is skipped rather than a tick delayed.
    (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kRenderNice);
    std::unique_ptr<sim::OffscreenGl> gl;
    std::unique_ptr<sim::SceneRenderer> renderer;
    try {
      int w = 16;
      int h = 16;
      for (const auto & c : cameras_) {
        w = std::max(w, c->planned.spec.width);
        h = std::max(h, c->planned.spec.height);
      }
      gl = sim::make_offscreen_gl(render.gl, w, h);
      renderer = std::make_unique<sim::SceneRenderer>(
          model_path, w, h, sim::RenderQuality{render.shadow_size, render.multisamples});
      if (renderer->qpos_size() != feed_.state_size()) {
        throw ConfigError("cameras: scene '" + model_path.string() + "' has " +
                          std::to_string(renderer->qpos_size()) +
                          " qpos entries, the physics model " + std::to_string(feed_.state_size()) +
                          " (a scene is the physics model's bodies and joints, restyled)");
      }
      for (auto & c : cameras_) {
        c->camera_id = renderer->camera_id(c->planned.spec.mjcf_camera);
        const CameraSpec & s = c->planned.spec;
        const sim::Pinhole k =
            sim::pinhole_from_fovy(renderer->camera_fovy_deg(c->camera_id), s.width, s.height);
        sensor_msgs_msg_dds__CameraInfo_ & info = c->info;
        info.height = static_cast<std::uint32_t>(s.height);
        info.width = static_cast<std::uint32_t>(s.width);
        info.distortion_model = kPlumbBob;
        info.d._buffer = c->distortion.data();
        info.d._length = info.d._maximum = static_cast<std::uint32_t>(c->distortion.size());
        info.d._release = false;
        const double kk[9] = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
        std::copy(kk, kk + 9, info.k);
        const double rr[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        std::copy(rr, rr + 9, info.r);
        const double pp[12] = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
        std::copy(pp, pp + 12, info.p);
        info.header.frame_id = c->frame_id.data();
      }
      gl_ = gl->describe() + ", shadow map " + std::to_string(render.shadow_size) +
            ", multisamples " + std::to_string(render.multisamples);
      ready.set_value();
    } catch (...) {
      ready.set_exception(std::current_exception());
      return;
    }
    while (!stop_.load(std::memory_order_acquire)) {
      const FrameState * state = feed_.wait_next(kStopSliceNs);
      if (state == nullptr) continue;
      std::uint32_t rendered = 0;
      for (std::size_t i = 0; i < cameras_.size(); ++i) {
        if ((state->cameras & (1U << i)) == 0) continue;
        Camera & c = *cameras_[i];
        const CameraSpec & s = c.planned.spec;
        renderer->render(state->state.data(), c.camera_id, s.width, s.height, c.rgb.data(),
                         s.depth ? c.depth.data() : nullptr);
        if (publish(c, *state)) rendered |= 1U << i;
      }
      feed_.published(*state, rendered);
    }
    renderer.reset();  // GL objects go while the context is still current
  });
  try {
    started.get();
  } catch (...) {
    thread_.join();
    throw;
  }
}

CameraPublisher::~CameraPublisher()
{
  stop_.store(true, std::memory_order_release);
  feed_.wake();
  if (thread_.joinable()) thread_.join();
}

void CameraPublisher::create_writers(dds_entity_t participant, const std::string & ns)
{
  QosPtr qos = make_qos(kImageDepth);
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, kImageMaxBlocking);
  const auto writer = [&](const dds_topic_descriptor_t * type, const std::string & relative) {
    const std::string name = dds_topic_name(ns, relative);
    const dds_entity_t topic =
        check(dds_create_topic(participant, type, name.c_str(), nullptr, nullptr), "topic " + name);
    const dds_entity_t w =
        check(dds_create_writer(participant, topic, with_type_hash(qos.get(), type).get(), nullptr),
              "writer " + name);
    writers_.push_back(w);
    return w;
  };
  for (auto & c : cameras_) {
    const std::string & name = c->planned.spec.name;
    c->image_writer =
        writer(&sensor_msgs_msg_dds__Image__desc, topics::camera_topic(topics::kCameraImage, name));
    c->info_writer = writer(&sensor_msgs_msg_dds__CameraInfo__desc,
                            topics::camera_topic(topics::kCameraInfo, name));
    if (c->planned.spec.depth) {
      c->depth_writer = writer(&sensor_msgs_msg_dds__Image__desc,
                               topics::camera_topic(topics::kCameraDepth, name));
    }
  }
}

std::vector<std::string> CameraPublisher::names() const
{
  std::vector<std::string> out;
  for (const auto & c : cameras_) out.push_back(c->planned.spec.name);
  return out;
}

std::vector<double> CameraPublisher::published_rates_hz(double tick_rate_hz) const
{
  std::vector<double> out;
  for (const auto & c : cameras_) out.push_back(c->planned.published_rate_hz(tick_rate_hz));
  return out;
}

bool CameraPublisher::publish(Camera & c, const FrameState & state)
{
  const CameraSpec & s = c.planned.spec;
  builtin_interfaces_msg_dds__Time_ stamp{};
  stamp.sec = static_cast<std::int32_t>(state.stamp_ns / 1000000000LL);
  stamp.nanosec = static_cast<std::uint32_t>(state.stamp_ns % 1000000000LL);

  sensor_msgs_msg_dds__Image_ image{};
  image.header.stamp = stamp;
  image.header.frame_id = c.frame_id.data();
  image.height = static_cast<std::uint32_t>(s.height);
  image.width = static_cast<std::uint32_t>(s.width);
  image.encoding = kRgb8;
  image.is_bigendian = 0;
  image.step = static_cast<std::uint32_t>(s.width) * 3U;
  image.data._buffer = c.rgb.data();
  image.data._length = image.data._maximum = static_cast<std::uint32_t>(c.rgb.size());
  image.data._release = false;
  bool ok = dds_write(c.image_writer, &image) == DDS_RETCODE_OK;
  c.info.header.stamp = stamp;
  ok = dds_write(c.info_writer, &c.info) == DDS_RETCODE_OK && ok;
  if (c.depth_writer != 0) {
    image.encoding = k32Fc1;
    image.step = static_cast<std::uint32_t>(s.width) * 4U;
    image.data._buffer = reinterpret_cast<std::uint8_t *>(c.depth.data());
    image.data._length = image.data._maximum =
        static_cast<std::uint32_t>(c.depth.size() * sizeof(float));
    ok = dds_write(c.depth_writer, &image) == DDS_RETCODE_OK && ok;
  }
  return ok;
}

}  // namespace openral::hal
