#include "render/osmesa_library.hpp"

#include <dlfcn.h>

#include <string>

#include "core/error.hpp"

namespace render {
namespace {

OsmesaLibrary open_osmesa() {
  // the soname Debian's libosmesa6 installs, then the development link
  void* handle = nullptr;
  std::string reason;
  for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"}) {
    handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
    if (handle) break;
    if (reason.empty()) reason = dlerror();
  }
  if (!handle) throw core::RunError("cannot load libOSMesa for rendering (install libosmesa6): " + reason);
  OsmesaLibrary lib;
  auto entry = [handle](auto& fn, const char* name) {
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(handle, name));
    if (!fn) throw core::RunError(std::string("libOSMesa has no ") + name + " (Mesa 11.2 or later is needed)");
  };
  entry(lib.CreateContextAttribs, "OSMesaCreateContextAttribs");
  entry(lib.MakeCurrent, "OSMesaMakeCurrent");
  entry(lib.PixelStore, "OSMesaPixelStore");
  entry(lib.DestroyContext, "OSMesaDestroyContext");
  entry(lib.GetProcAddress, "OSMesaGetProcAddress");
  return lib;  // the handle stays open for the process's life: Mesa tears down in its exit handlers
}

}  // namespace

const OsmesaLibrary& osmesa_library() {
  static const OsmesaLibrary lib = open_osmesa();  // a failure is thrown again at the next call
  return lib;
}

}  // namespace render
