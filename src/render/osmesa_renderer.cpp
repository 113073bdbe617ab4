#include <GL/osmesa.h>
#include <GL/glext.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "render/osmesa_library.hpp"
#include "render/renderer.hpp"

namespace render {

namespace {

constexpr int kMaxSpecies = 32;  // size of the shader's colour table

const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec4 sphere;   // x, y (pixels, y up), depth (pixels), radius (pixels)
layout(location = 1) in uint species;
uniform vec2 viewport;
flat out vec4 v_sphere;
flat out uint v_species;
void main() {
  // one triangle round the sphere's silhouette, its inscribed circle half a pixel wider than
  // the disc (so every pixel centre the disc holds is inside): llvmpipe's cost is per
  // triangle set up far more than per fragment, and a square took two (0.14 s against 0.09 s
  // for the 54,000 spheres left of a 715,000-sphere heap)
  const vec2 corners[3] = vec2[3](vec2(0.0, 2.0), vec2(-1.7320508, -1.0), vec2(1.7320508, -1.0));
  vec2 p = sphere.xy + corners[gl_VertexID] * (sphere.w + 0.5);
  gl_Position = vec4(p / viewport * 2.0 - 1.0, 0.0, 1.0);
  v_sphere = sphere;
  v_species = species;
}
)";

// Ray-cast of an orthographic ray through the pixel centre: the sphere's first surface, or
// the cut plane where the sphere straddles it. Depth is exact, so spheres intersect correctly.
const char* kFragmentShader = R"(#version 450 core
flat in vec4 v_sphere;
flat in uint v_species;
uniform vec3 colours[32];
uniform float near_d;
uniform float far_d;
uniform float clip;
uniform int photo;
uniform vec3 light;   // direction the light travels, view space (x right, y up, z away)
out vec4 colour;
void main() {
  vec2 d = gl_FragCoord.xy - v_sphere.xy;
  float r2 = v_sphere.w * v_sphere.w;
  float d2 = dot(d, d);
  if (d2 > r2) discard;
  float h = sqrt(r2 - d2);
  float z = v_sphere.z - h;
  vec3 n = vec3(d, -h) / v_sphere.w;
  if (z < clip) {
    if (v_sphere.z + h <= clip) discard;
    z = clip;
    n = vec3(0.0, 0.0, -1.0);
  }
  gl_FragDepth = (z - near_d) / (far_d - near_d);
  vec3 c = colours[v_species];
  if (photo != 0) {
    float diffuse = max(dot(n, -light), 0.0);
    vec3 half_v = normalize(-light + vec3(0.0, 0.0, -1.0));
    float spec = pow(max(dot(n, half_v), 0.0), 24.0);
    c = c * (0.55 + 0.50 * diffuse) + vec3(0.15 * spec);
  }
  colour = vec4(clamp(c, 0.0, 1.0), 1.0);
}
)";

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// Every GL entry point is fetched through OSMesaGetProcAddress from the libOSMesa that
// osmesa_library() opened (never from libGL: glvnd's would draw into no context, black).
struct OsmesaRenderer::Impl {
  // every GL call runs on this thread, which owns the context (GL contexts are per thread)
  std::thread thread;
  std::mutex mutex;
  std::condition_variable wake;
  std::deque<std::packaged_task<void()>> jobs;
  bool stopping = false;
  std::shared_future<void> ready;  // context made and shaders compiled (or the error, rethrown by every get)

  std::future<void> post(std::function<void()> job) {
    std::packaged_task<void()> task(std::move(job));
    auto f = task.get_future();
    {
      std::lock_guard<std::mutex> lock(mutex);
      jobs.push_back(std::move(task));
    }
    wake.notify_one();
    return f;
  }
  void serve() {
    for (;;) {
      std::packaged_task<void()> task;
      {
        std::unique_lock<std::mutex> lock(mutex);
        wake.wait(lock, [&] { return stopping || !jobs.empty(); });
        if (jobs.empty()) return;
        task = std::move(jobs.front());
        jobs.pop_front();
      }
      task();
    }
  }

  OSMesaContext ctx = nullptr;
  // the colour buffer GL draws into; left uninitialised (every frame clears it first), and
  // kept when a smaller frame follows a larger one
  std::unique_ptr<unsigned char[]> buffer;
  std::size_t buffer_bytes = 0;
  GLuint program = 0, vao = 0, vbo = 0;
  GLint u_viewport = -1, u_colours = -1, u_near = -1, u_far = -1, u_clip = -1, u_photo = -1, u_light = -1;

#define SEGHEAP_GL(type, name) type name = nullptr;
#define SEGHEAP_GL_FUNCTIONS(X)                                                                                    \
  X(decltype(&::glViewport), Viewport)                                                                             \
  X(decltype(&::glClearColor), ClearColor)                                                                         \
  X(decltype(&::glClearDepth), ClearDepth)                                                                         \
  X(decltype(&::glEnable), Enable)                                                                                 \
  X(decltype(&::glDepthFunc), DepthFunc)                                                                           \
  X(decltype(&::glClear), Clear)                                                                                   \
  X(decltype(&::glFinish), Finish)                                                                                 \
  X(decltype(&::glGetError), GetError)                                                                             \
  X(decltype(&::glGetString), GetString)                                                                           \
  X(PFNGLCREATESHADERPROC, CreateShader)                                                                           \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                                                           \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                                                                         \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                                                             \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                                                   \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                                                           \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                                                         \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                                                           \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                                                             \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                                                           \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                                                                 \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                                                         \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                                                               \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                                                               \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                                                                 \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                                                                 \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                                                                 \
  X(PFNGLUNIFORM3FPROC, Uniform3f)                                                                                 \
  X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                                                               \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                                                                     \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                                                     \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                                                               \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                                                               \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                                                               \
  X(PFNGLBUFFERDATAPROC, BufferData)                                                                               \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                                                         \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                                                             \
  X(PFNGLVERTEXATTRIBIPOINTERPROC, VertexAttribIPointer)                                                           \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)                                                     \
  X(PFNGLVERTEXATTRIBDIVISORPROC, VertexAttribDivisor)                                                             \
  X(PFNGLDRAWARRAYSINSTANCEDBASEINSTANCEPROC, DrawArraysInstancedBaseInstance)                                     \
  X(decltype(&::glFlush), Flush)
  SEGHEAP_GL_FUNCTIONS(SEGHEAP_GL)

  void load() {
#define SEGHEAP_LOAD(type, name)                                                           \
  name = reinterpret_cast<type>(osmesa_library().GetProcAddress("gl" #name));                        \
  if (!name) throw core::RunError("OSMesa has no gl" #name " (a GL 4.5 core context is needed)");
    SEGHEAP_GL_FUNCTIONS(SEGHEAP_LOAD)
#undef SEGHEAP_LOAD
  }
#undef SEGHEAP_GL

  GLuint compile(GLenum kind, const char* source) {
    const GLuint s = CreateShader(kind);
    ShaderSource(s, 1, &source, nullptr);
    CompileShader(s);
    GLint ok = 0;
    GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048];
      GetShaderInfoLog(s, sizeof log, nullptr, log);
      throw core::RunError(std::string("renderer shader does not compile: ") + log);
    }
    return s;
  }

  void make_current(int w, int h) {
    const std::size_t bytes = static_cast<std::size_t>(w) * h * 4;
    if (bytes > buffer_bytes) buffer.reset(new unsigned char[bytes]), buffer_bytes = bytes;
    if (!osmesa_library().MakeCurrent(ctx, buffer.get(), GL_UNSIGNED_BYTE, w, h))
      throw core::RunError("OSMesaMakeCurrent failed for a " + std::to_string(w) + " x " + std::to_string(h) + " buffer");
    osmesa_library().PixelStore(OSMESA_Y_UP, 0);  // row 0 at the top, as cv::Mat
  }
};

Style parse_style(const std::string& text) {
  if (text == "analysis") return Style::Analysis;
  if (text == "photo") return Style::Photo;
  throw core::InputError("--style", "expected analysis or photo, got '" + text + "'");
}

cv::Mat3b NullRenderer::draw(const SceneFrame& frame, const DrawOptions&, DrawStats* stats) {
  ++frames;
  if (stats) *stats = {};
  const auto& b = frame.background;
  return cv::Mat3b(frame.camera.height(), frame.camera.width(), cv::Vec3b(b[2], b[1], b[0]));
}

void OsmesaRenderer::init() {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 4, OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
  impl_->ctx = osmesa_library().CreateContextAttribs(attribs, nullptr);
  if (!impl_->ctx) throw core::RunError("OSMesa cannot create a GL 4.5 core context (is libosmesa6 installed?)");
  auto& g = *impl_;
  try {
    g.make_current(1, 1);
    g.load();
    const GLuint vs = g.compile(GL_VERTEX_SHADER, kVertexShader), fs = g.compile(GL_FRAGMENT_SHADER, kFragmentShader);
    g.program = g.CreateProgram();
    g.AttachShader(g.program, vs);
    g.AttachShader(g.program, fs);
    g.LinkProgram(g.program);
    g.DeleteShader(vs);
    g.DeleteShader(fs);
    GLint ok = 0;
    g.GetProgramiv(g.program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048];
      g.GetProgramInfoLog(g.program, sizeof log, nullptr, log);
      throw core::RunError(std::string("renderer shaders do not link: ") + log);
    }
    g.u_viewport = g.GetUniformLocation(g.program, "viewport");
    g.u_colours = g.GetUniformLocation(g.program, "colours");
    g.u_near = g.GetUniformLocation(g.program, "near_d");
    g.u_far = g.GetUniformLocation(g.program, "far_d");
    g.u_clip = g.GetUniformLocation(g.program, "clip");
    g.u_photo = g.GetUniformLocation(g.program, "photo");
    g.u_light = g.GetUniformLocation(g.program, "light");
    g.GenVertexArrays(1, &g.vao);
    g.GenBuffers(1, &g.vbo);
    g.BindVertexArray(g.vao);
    g.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
    g.VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(ScreenSphere), nullptr);
    g.VertexAttribIPointer(1, 1, GL_UNSIGNED_INT, sizeof(ScreenSphere), reinterpret_cast<void*>(offsetof(ScreenSphere, species)));
    g.EnableVertexAttribArray(0);
    g.EnableVertexAttribArray(1);
    g.VertexAttribDivisor(0, 1);
    g.VertexAttribDivisor(1, 1);
  } catch (...) {
    osmesa_library().DestroyContext(impl_->ctx);
    impl_->ctx = nullptr;
    throw;
  }
  // llvmpipe compiles shader variants at the first draw; do it now, off the caller's time
  SceneFrame f;
  f.species.push_back({"warm-up", {200, 200, 200}, 0});
  f.spheres.push_back({{0.5e-3, 0.5e-3, 0.5e-3}, 0.3e-3, 0});
  f.camera.x_max = f.camera.y_max = f.camera.z_max = 1e-3;
  for (auto style : {Style::Analysis, Style::Photo}) {
    ScreenScene scene = project(f);
    clear_on_gl_thread(*impl_, f.camera.width(), f.camera.height(), f.background);
    draw_on_gl_thread(f, scene, style);
  }
}

OsmesaRenderer::OsmesaRenderer() : impl_(std::make_unique<Impl>()) {
  impl_->thread = std::thread([this] { impl_->serve(); });
  impl_->ready = impl_->post([this] { init(); }).share();
}



OsmesaRenderer::~OsmesaRenderer() {
  auto& g = *impl_;
  g.post([&g] {
     if (!g.ctx) return;
     g.make_current(1, 1);
     g.DeleteBuffers(1, &g.vbo);
     g.DeleteVertexArrays(1, &g.vao);
     g.DeleteProgram(g.program);
     osmesa_library().DestroyContext(g.ctx);
   }).wait();
  {
    std::lock_guard<std::mutex> lock(g.mutex);
    g.stopping = true;
  }
  g.wake.notify_one();
  g.thread.join();
}

std::string OsmesaRenderer::gl_renderer() const {
  impl_->ready.wait();
  std::string name = "(unknown)";
  auto& g = *impl_;
  g.post([&g, &name] {
     if (!g.ctx) return;
     if (const auto* s = g.GetString(GL_RENDERER)) name = reinterpret_cast<const char*>(s);
   }).get();
  return name;
}

cv::Mat3b OsmesaRenderer::draw(const SceneFrame& frame, const DrawOptions& options, DrawStats* stats) {
  auto& g = *impl_;
  if (frame.species.size() > std::size_t(kMaxSpecies))
    throw core::InputError("render", "at most " + std::to_string(kMaxSpecies) + " species can be drawn");
  DrawStats st;
  const int w = frame.camera.width(), h = frame.camera.height();
  // the GL thread finishes making its context (the first frame), then sizes its buffers,
  // while this one projects and culls
  // ... and clears them, so that their first touches (30 MB of fresh pages at 1910 x 2000 px)
  // fall on the GL thread's core rather than in the draw
  auto sized = g.post([&g, w, h, bg = frame.background] {
    if (g.ctx) clear_on_gl_thread(g, w, h, bg);
  });
  auto t0 = std::chrono::steady_clock::now();
  ScreenScene scene = project(frame);
  st.project_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  // while the GL thread makes its context (a first frame) it takes a core, and a second
  // culling thread in its way cost more than it gained: the cull then runs on this thread
  // alone (the front view of a 715,000-sphere heap from read to PNG in a median 0.25 s
  // against 0.29-0.34 s on 2 cores; bench/RESULTS.md)
  const bool making_context = g.ready.wait_for(std::chrono::seconds(0)) != std::future_status::ready;
  if (options.cull) st.cull = cull_hidden(scene, making_context ? 1 : 0);
  else st.cull.before = st.cull.kept = scene.spheres.size();
  st.cull_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  // the image read back into, first touched here while the GL thread still makes its
  // context (10 ms longer than the cull of a 715,000-sphere heap)
  cv::Mat3b out(h, w, cv::Vec3b(0, 0, 0));
  sized.get();
  g.ready.get();  // rethrows a failure to make the context
  st.context_wait_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  g.post([&] { draw_on_gl_thread(frame, scene, options.style); }).get();
  st.draw_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  cv::cvtColor(cv::Mat(h, w, CV_8UC4, g.buffer.get()), out, cv::COLOR_RGBA2BGR);  // into out, as sized
  st.readback_s = seconds_since(t0);
  if (stats) *stats = st;
  return out;
}

// Sizes the buffers to the frame and clears them to its background, finished: llvmpipe
// writes every pixel of both buffers here, so the draw that follows (without a clear of
// its own) touches no fresh page.
void OsmesaRenderer::clear_on_gl_thread(Impl& g, int w, int h, const Rgb& bg) {
  g.make_current(w, h);
  g.Viewport(0, 0, w, h);
  g.ClearColor(bg[0] / 255.0f, bg[1] / 255.0f, bg[2] / 255.0f, 1.0f);
  g.ClearDepth(1.0);
  g.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  g.Finish();
}

void OsmesaRenderer::draw_on_gl_thread(const SceneFrame& frame, const ScreenScene& scene, Style style) {
  auto& g = *impl_;
  const int w = scene.width, h = scene.height;
  g.Enable(GL_DEPTH_TEST);
  g.DepthFunc(GL_LESS);
  g.UseProgram(g.program);
  std::vector<float> colours(3 * kMaxSpecies, 0.0f);
  for (std::size_t i = 0; i < frame.species.size(); ++i)
    for (int k = 0; k < 3; ++k) colours[3 * i + k] = frame.species[i].colour[k] / 255.0f;
  g.Uniform3fv(g.u_colours, kMaxSpecies, colours.data());
  g.Uniform2f(g.u_viewport, float(w), float(h));
  g.Uniform1f(g.u_near, scene.near);
  g.Uniform1f(g.u_far, scene.far);
  g.Uniform1f(g.u_clip, scene.clip);
  g.Uniform1i(g.u_photo, style == Style::Photo ? 1 : 0);
  // light from the upper left, slightly in front: x right, y up, z away from the viewer
  const float lx = 0.45f, ly = -0.55f, lz = 0.70f, ln = std::sqrt(lx * lx + ly * ly + lz * lz);
  g.Uniform3f(g.u_light, lx / ln, ly / ln, lz / ln);
  g.BindVertexArray(g.vao);
  g.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
  g.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(scene.spheres.size() * sizeof(ScreenSphere)),
               scene.spheres.data(), GL_STREAM_DRAW);
  // in parts of ~16,000 spheres, each flushed: llvmpipe sets up and bins a draw's triangles on
  // this thread and rasterises them on its own threads once flushed, so one part is
  // rasterised while the next is set up (0.07-0.08 s against 0.10-0.12 s in one draw for the
  // 54,000 spheres left of a 715,000-sphere heap)
  const std::size_t n = scene.spheres.size(), parts = std::clamp<std::size_t>(n / 16384, 1, 8);
  for (std::size_t k = 0; k < parts; ++k) {
    const std::size_t a = n * k / parts, b = n * (k + 1) / parts;
    if (b > a) g.DrawArraysInstancedBaseInstance(GL_TRIANGLES, 0, 3, GLsizei(b - a), GLuint(a));
    if (parts > 1) g.Flush();
  }
  g.Finish();
  if (const GLenum err = g.GetError(); err != GL_NO_ERROR)
    throw core::RunError("GL error " + std::to_string(err) + " while rendering");
}

}  // namespace render
