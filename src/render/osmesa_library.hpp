// libOSMesa, opened the first time a renderer is made rather than linked: it brings
// llvmpipe and LLVM (~120 MB of shared libraries, with static constructors of their own),
// which every segheap command would otherwise load and initialise at start, render or not.
#pragma once
#include <GL/osmesa.h>

namespace render {

struct OsmesaLibrary {
  decltype(&OSMesaCreateContextAttribs) CreateContextAttribs = nullptr;
  decltype(&OSMesaMakeCurrent) MakeCurrent = nullptr;
  decltype(&OSMesaPixelStore) PixelStore = nullptr;
  decltype(&OSMesaDestroyContext) DestroyContext = nullptr;
  decltype(&OSMesaGetProcAddress) GetProcAddress = nullptr;
};

// Opens libOSMesa once (thread-safe) and returns its entry points; core::RunError naming
// the library and the loader's reason when it is not installed or lacks one of them.
const OsmesaLibrary& osmesa_library();

}  // namespace render
