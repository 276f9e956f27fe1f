// The gdmr library in one include: build a PSLG from arrays or read it (api/input.h), say what mesh you want
// (api/mesh_options.h), mesh it with gdmr::refine or step a gdmr::Mesher (api/mesher.h), and get flat arrays
// back (api/mesh_arrays.h). With CMake: find_package(gdmr REQUIRED) and target_link_libraries(app gdmr::gdmr);
// the installed headers keep the source layout, so this is #include "api/gdmr.h" (and "core/mesh.h" etc.).
#pragma once
#include "api/backend_select.h"
#include "api/input.h"
#include "api/mesh_arrays.h"
#include "api/mesh_options.h"
#include "api/mesher.h"
#include "api/triangle_switches.h"
#include "core/error.h"
