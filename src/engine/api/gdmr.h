// The gdmr library in one include: build a PSLG from arrays or read it (api/input.h), say what mesh you want
// (api/mesh_options.h), mesh it with gdmr::refine or step a gdmr::Mesher (api/mesher.h), and get flat arrays
// back (api/mesh_arrays.h). With CMake: find_package(gdmr REQUIRED) and target_link_libraries(app gdmr::gdmr);
// installed, this is #include <gdmr/gdmr.h> (gdmr/gdmr.h), and the other headers <gdmr/core/mesh.h> etc.
#pragma once
#include "backend_select.h"
#include "input.h"
#include "mesh_arrays.h"
#include "mesh_options.h"
#include "mesher.h"
#include "triangle_switches.h"
#include "../core/error.h"
