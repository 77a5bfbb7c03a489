#include "figures/render.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <open3d/geometry/Image.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/utility/Logging.h>
#include <open3d/visualization/visualizer/RenderOption.h>
#include <open3d/visualization/visualizer/ViewControl.h>
#include <open3d/visualization/visualizer/Visualizer.h>

#include "core/errors.h"

namespace pr {
namespace {

// ---------------------------------------------------------------- colormaps
// Stops at evenly spaced t, linearly interpolated; viridis/plasma are matplotlib's 11-step samples,
// coolwarm is Moreland's diverging map (for signed fields).
struct Colormap {
  const char* name;
  std::vector<std::array<int, 3>> stops;
};

const std::vector<Colormap>& colormaps() {
  static const std::vector<Colormap> maps = {
      {"viridis",
       {{0x44, 0x01, 0x54},
        {0x48, 0x24, 0x75},
        {0x41, 0x44, 0x87},
        {0x35, 0x5f, 0x8d},
        {0x2a, 0x78, 0x8e},
        {0x21, 0x91, 0x8c},
        {0x22, 0xa8, 0x84},
        {0x44, 0xbf, 0x70},
        {0x7a, 0xd1, 0x51},
        {0xbd, 0xdf, 0x26},
        {0xfd, 0xe7, 0x25}}},
      {"plasma",
       {{0x0d, 0x08, 0x87},
        {0x41, 0x04, 0x9d},
        {0x6a, 0x00, 0xa8},
        {0x8f, 0x0d, 0xa4},
        {0xb1, 0x2a, 0x90},
        {0xcc, 0x47, 0x78},
        {0xe1, 0x64, 0x62},
        {0xf2, 0x84, 0x4b},
        {0xfc, 0xa6, 0x36},
        {0xfc, 0xce, 0x25},
        {0xf0, 0xf9, 0x21}}},
      {"coolwarm",
       {{0x3b, 0x4c, 0xc0}, {0x8d, 0xb0, 0xfe}, {0xdd, 0xdd, 0xdd}, {0xf4, 0x9a, 0x7b}, {0xb4, 0x04, 0x26}}},
      {"gray", {{0x20, 0x20, 0x20}, {0xf0, 0xf0, 0xf0}}},
  };
  return maps;
}

const Colormap& find_colormap(const std::string& name) {
  for (const auto& map : colormaps())
    if (name == map.name) return map;
  std::string known;
  for (const auto& map : colormaps()) known += std::string(known.empty() ? "" : ", ") + map.name;
  throw InvalidInputError("colormap '" + name + "': unknown (known: " + known + ")");
}

Eigen::Vector3d sample(const Colormap& map, double t) {
  if (!(t > 0.0)) t = 0.0;  // also catches NaN
  if (t > 1.0) t = 1.0;
  const double position = t * static_cast<double>(map.stops.size() - 1);
  const std::size_t lower = std::min(static_cast<std::size_t>(position), map.stops.size() - 2);
  const double w = position - static_cast<double>(lower);
  Eigen::Vector3d color;
  for (int c = 0; c < 3; ++c)
    color(c) = ((1.0 - w) * map.stops[lower][c] + w * map.stops[lower + 1][c]) / 255.0;
  return color;
}

double percentile(std::vector<double> sorted_values, double p) {
  std::sort(sorted_values.begin(), sorted_values.end());
  const double position = p * static_cast<double>(sorted_values.size() - 1);
  const std::size_t lower = static_cast<std::size_t>(position);
  const std::size_t upper = std::min(lower + 1, sorted_values.size() - 1);
  const double w = position - static_cast<double>(lower);
  return (1.0 - w) * sorted_values[lower] + w * sorted_values[upper];
}

// ---------------------------------------------------------------- X display
std::mutex g_display_mutex;
pid_t g_xvfb_pid = -1;

void stop_xvfb() {
  if (g_xvfb_pid <= 0) return;
  ::kill(g_xvfb_pid, SIGTERM);
  int status = 0;
  ::waitpid(g_xvfb_pid, &status, 0);
  g_xvfb_pid = -1;
}

std::filesystem::path find_in_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::filesystem::path candidate = std::filesystem::path(dir) / program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

std::string read_small_file(const std::string& path) {
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.size() > 2000) text = text.substr(text.size() - 2000);
  for (char& c : text)
    if (c == '\n') c = ' ';
  return text;
}

// Starts Xvfb, returns its display number once it accepts connections. -displayfd makes the server
// choose an unused display number itself (no race with other processes starting servers) and write
// it to the pipe only after its sockets are listening.
int start_xvfb() {
  const std::filesystem::path xvfb = find_in_path("Xvfb");
  if (xvfb.empty())
    throw ExternalToolError("figure rendering needs Xvfb (apt-get install xvfb) or a DISPLAY");
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0)
    throw ExternalToolError(std::string("Xvfb: pipe failed: ") + std::strerror(errno));
  char log_path[] = "/tmp/pr_xvfb_XXXXXX";
  const int log_fd = ::mkstemp(log_path);
  const bool on_main_thread = ::getpid() == static_cast<pid_t>(::syscall(SYS_gettid));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw ExternalToolError(std::string("Xvfb: fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // Child. PDEATHSIG stops the server even if the parent crashes; it fires when the forking
    // *thread* ends, so only use it when that thread is the main thread.
    if (on_main_thread) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(1);
    }
    ::close(pipe_fds[0]);
    const int devnull = ::open("/dev/null", O_RDWR);
    ::dup2(devnull, 0);
    ::dup2(devnull, 1);
    ::dup2(log_fd >= 0 ? log_fd : devnull, 2);
    ::setsid();  // own process group: a terminal's Ctrl-C reaches us, and we stop it at exit
    const std::string fd_arg = std::to_string(pipe_fds[1]);
    ::execl(xvfb.c_str(), "Xvfb", "-displayfd", fd_arg.c_str(), "-screen", "0", "1280x1024x24", "-nolisten",
            "tcp", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  if (log_fd >= 0) ::close(log_fd);
  std::string reply;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (reply.find('\n') == std::string::npos) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd pfd{pipe_fds[0], POLLIN, 0};
    const int ready = ::poll(&pfd, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) break;
    char buffer[64];
    const ssize_t n = ::read(pipe_fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the server exited
    reply.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  const std::string log = read_small_file(log_path);
  ::unlink(log_path);
  if (reply.find('\n') == std::string::npos) {
    ::kill(pid, SIGTERM);
    int status = 0;
    ::waitpid(pid, &status, 0);
    throw ExternalToolError("Xvfb (" + xvfb.string() +
                            ") did not start: " + (log.empty() ? "no output" : log));
  }
  g_xvfb_pid = pid;
  return std::stoi(reply);
}

// ---------------------------------------------------------------- rendering
std::mutex g_render_mutex;  // one OpenGL context at a time: the legacy Visualizer is not thread-safe

Eigen::Vector3d orthogonal_up(const Eigen::Vector3d& front, const Eigen::Vector3d& up_hint) {
  Eigen::Vector3d up = up_hint - up_hint.dot(front) * front;
  if (up.norm() < 1e-6 * std::max(1.0, up_hint.norm())) {
    // Looking along the up hint: fall back to the world axis least aligned with the view.
    Eigen::Index axis;
    front.cwiseAbs().minCoeff(&axis);
    const Eigen::Vector3d fallback = Eigen::Vector3d::Unit(axis);
    up = fallback - fallback.dot(front) * front;
  }
  return up.normalized();
}

}  // namespace

std::vector<std::string> colormap_names() {
  std::vector<std::string> names;
  for (const auto& map : colormaps()) names.emplace_back(map.name);
  return names;
}

Eigen::Vector3d colormap_color(const std::string& colormap, double t) {
  return sample(find_colormap(colormap), t);
}

void resolve_value_range(const Vec& values, const RenderOptions& options, double& vmin, double& vmax) {
  if (values.size() == 0) throw InvalidInputError("render: empty field");
  std::vector<double> data(values.data(), values.data() + values.size());
  for (double v : data)
    if (!std::isfinite(v)) throw InvalidInputError("render: field has a non-finite value");
  vmin = std::isnan(options.vmin) ? percentile(data, 0.01) : options.vmin;
  vmax = std::isnan(options.vmax) ? percentile(data, 0.99) : options.vmax;
  if (vmax < vmin) throw InvalidInputError("render: vmax < vmin");
}

Eigen::MatrixX3d field_colors(const Vec& values, const RenderOptions& options) {
  const Colormap& map = find_colormap(options.colormap);
  double vmin = 0, vmax = 0;
  resolve_value_range(values, options, vmin, vmax);
  const double span = vmax - vmin;
  Eigen::MatrixX3d colors(values.size(), 3);
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double t = span > 0 ? (values(i) - vmin) / span : 0.5;
    colors.row(i) = sample(map, t).transpose();
  }
  return colors;
}

void ensure_display() {
  std::lock_guard<std::mutex> lock(g_display_mutex);
  const char* display = std::getenv("DISPLAY");
  if (display && *display) return;
  const int number = start_xvfb();
  const std::string name = ":" + std::to_string(number);
  ::setenv("DISPLAY", name.c_str(), 1);
  // Registered before Open3D creates its GLFW context, so the context's teardown (a static
  // destructor, run earlier) still finds the server alive.
  static bool registered = false;
  if (!registered) {
    std::atexit(stop_xvfb);
    registered = true;
  }
}

Image render_scalar_field(const TriMesh& mesh, const Vec& values, const RenderOptions& options) {
  namespace vis = open3d::visualization;
  if (mesh.num_vertices() == 0 || mesh.num_faces() == 0) throw InvalidInputError("render: empty mesh");
  if (values.size() != mesh.num_vertices())
    throw InvalidInputError("render: field has " + std::to_string(values.size()) + " values for " +
                            std::to_string(mesh.num_vertices()) + " vertices");
  if (options.width <= 0 || options.height <= 0 || options.width > 1280 || options.height > 1024)
    throw InvalidInputError("render: image size must be within 1280x1024 (the Xvfb screen)");
  if (!(options.fill > 0.0 && options.fill <= 1.0)) throw InvalidInputError("render: fill must be in (0, 1]");
  if (options.view_direction.norm() == 0.0) throw InvalidInputError("render: zero view direction");
  const Eigen::MatrixX3d colors = field_colors(values, options);

  auto o3d_mesh = std::make_shared<open3d::geometry::TriangleMesh>();
  o3d_mesh->vertices_.reserve(static_cast<std::size_t>(mesh.num_vertices()));
  o3d_mesh->vertex_colors_.reserve(static_cast<std::size_t>(mesh.num_vertices()));
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    o3d_mesh->vertices_.emplace_back(mesh.V.row(i).transpose());
    o3d_mesh->vertex_colors_.emplace_back(colors.row(i).transpose());
  }
  o3d_mesh->triangles_.reserve(static_cast<std::size_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) o3d_mesh->triangles_.emplace_back(mesh.F.row(f).transpose());
  o3d_mesh->ComputeVertexNormals();

  // Camera frame and the mesh's extent projected on the image plane.
  const Eigen::Vector3d front = options.view_direction.normalized();
  const Eigen::Vector3d up = orthogonal_up(front, options.up);
  const Eigen::Vector3d right = up.cross(front);
  const Eigen::VectorXd u = mesh.V * right, v = mesh.V * up, w = mesh.V * front;
  const double u_mid = 0.5 * (u.maxCoeff() + u.minCoeff()), v_mid = 0.5 * (v.maxCoeff() + v.minCoeff());
  const double w_mid = 0.5 * (w.maxCoeff() + w.minCoeff());
  const Eigen::Vector3d lookat = u_mid * right + v_mid * up + w_mid * front;
  const double aspect = static_cast<double>(options.width) / options.height;
  const double half_u = 0.5 * (u.maxCoeff() - u.minCoeff()), half_v = 0.5 * (v.maxCoeff() - v.minCoeff());
  const double fill_side =
      options.width >= options.height ? 1.0 : aspect;  // fill applies to the shorter side
  double half_height = std::max(half_u / aspect, half_v) / (options.fill * fill_side);
  if (!(half_height > 0)) half_height = 1.0;  // a degenerate (point-like) projection

  std::lock_guard<std::mutex> lock(g_render_mutex);
  ensure_display();
  const auto verbosity = open3d::utility::GetVerbosityLevel();
  if (!std::getenv("PR_OPEN3D_VERBOSE"))
    open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  struct RestoreVerbosity {
    open3d::utility::VerbosityLevel level;
    ~RestoreVerbosity() { open3d::utility::SetVerbosityLevel(level); }
  } restore{verbosity};

  // XOpenDisplay fails now and then with EAGAIN / ECONNRESET when the X server is slow to accept
  // (measured: ~8% of back-to-back connections to a fresh Xvfb on a loaded 2-core machine), so
  // retry, each time with a fresh Visualizer (a failed one may keep its failed GLFW context).
  std::unique_ptr<vis::Visualizer> window;
  for (int attempt = 0; attempt < 8 && !window; ++attempt) {
    if (attempt > 0) std::this_thread::sleep_for(std::chrono::milliseconds(25 << std::min(attempt, 5)));
    auto candidate = std::make_unique<vis::Visualizer>();
    if (candidate->CreateVisualizerWindow("paper_repro", options.width, options.height, 0, 0,
                                          /*visible=*/false))
      window = std::move(candidate);
  }
  if (!window)
    throw ExternalToolError(std::string("render: Open3D could not create an OpenGL window on DISPLAY=") +
                            (std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "") +
                            " (needs GLX; under Xvfb Mesa's llvmpipe provides it)");
  vis::Visualizer& visualizer = *window;
  struct DestroyWindow {
    vis::Visualizer& v;
    ~DestroyWindow() { v.DestroyVisualizerWindow(); }
  } destroy{visualizer};
  visualizer.AddGeometry(o3d_mesh);

  vis::RenderOption& render = visualizer.GetRenderOption();
  render.background_color_ = options.background;
  render.mesh_shade_option_ = vis::RenderOption::MeshShadeOption::SmoothShade;
  render.mesh_color_option_ = vis::RenderOption::MeshColorOption::Color;
  render.mesh_show_back_face_ = true;  // open meshes (scans with holes) show their inside
  render.light_on_ = options.shading;
  // One matte headlight: where the surface faces the camera, the pixel is the colormap colour
  // itself (ambient + diffuse = 1, no specular), so colours stay readable against the colorbar.
  render.light_ambient_color_ = Eigen::Vector3d::Constant(options.ambient);
  for (int i = 0; i < 4; ++i) {
    render.light_position_relative_[i] = Eigen::Vector3d(0, 0, 2);
    render.light_color_[i] = Eigen::Vector3d::Ones();
    render.light_diffuse_power_[i] = i == 0 ? 1.0 - options.ambient : 0.0;
    render.light_specular_power_[i] = 0.0;
  }

  vis::ViewControl& view = visualizer.GetViewControl();
  view.ChangeFieldOfView(
      -180.0);  // clamps to the minimum field of view, where Open3D switches to orthographic
  view.SetFront(front);
  view.SetUp(up);
  view.SetLookat(lookat);
  // Open3D's orthographic half-height is zoom × the largest side of the geometry's bounding box.
  const Eigen::Vector3d extent = o3d_mesh->GetMaxBound() - o3d_mesh->GetMinBound();
  view.SetZoom(half_height / extent.maxCoeff());

  visualizer.PollEvents();
  visualizer.UpdateRender();
  const std::shared_ptr<open3d::geometry::Image> buffer = visualizer.CaptureScreenFloatBuffer(true);
  if (!buffer || buffer->width_ != options.width || buffer->height_ != options.height ||
      buffer->num_of_channels_ != 3 || buffer->bytes_per_channel_ != 4)
    throw ExternalToolError("render: Open3D returned a framebuffer of unexpected size or format");

  Image image;
  image.width = options.width;
  image.height = options.height;
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  const float* data = reinterpret_cast<const float*>(buffer->data_.data());
  for (std::size_t i = 0; i < image.rgb.size(); ++i)
    image.rgb[i] = static_cast<std::uint8_t>(std::lround(std::clamp(data[i], 0.0f, 1.0f) * 255.0f));
  return image;
}

}  // namespace pr
