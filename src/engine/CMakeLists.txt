# gdmr_engine: everything but the front ends. Sub-folders are the architecture:
#   core/        mesh layout (shared with the GPU), predicates, geometry, input types
#   io/          readers and writers of file formats (know no algorithm)
#   triangulate/ the initial (constrained or conforming) Delaunay triangulation, via CGAL
#   refine/      the driver loop, the backend interface, the host MIS
#   coarsen/     after refinement: removes the Steiner points the bounds do not need
#   check/       the mesh checker and quality statistics
#   backends/    one folder per backend (cpu = the serial reference)
file(GLOB_RECURSE GDMR_ENGINE_SOURCES CONFIGURE_DEPENDS
  core/*.cpp io/*.cpp triangulate/*.cpp refine/*.cpp coarsen/*.cpp check/*.cpp backends/cpu/*.cpp)
add_library(gdmr_engine STATIC ${GDMR_ENGINE_SOURCES})
# In the tree every source includes "core/mesh.h" through this folder. Installed, the headers keep this layout
# under include/gdmr (cmake/Install.cmake) and consumers get include/ alone: they write <gdmr/gdmr.h>, no generic
# "core/..." name reaches their include path, and the headers find each other by relative includes.
target_include_directories(gdmr_engine PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# zlib: the compressed PNG and the binary VTU (io/svg_writer.cpp, io/vtu_writer.cpp).
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
# CGAL is private: no public header includes it. The static library still needs CGAL's libraries (GMP, MPFR)
# at link time, so an installed gdmr names those files rather than the CGAL package: consumers need no CGAL.
target_link_libraries(gdmr_engine PUBLIC Threads::Threads PRIVATE $<BUILD_INTERFACE:CGAL::CGAL> ZLIB::ZLIB)
get_target_property(gdmr_cgal_libraries CGAL::CGAL INTERFACE_LINK_LIBRARIES)
foreach(lib IN LISTS gdmr_cgal_libraries)
  if(IS_ABSOLUTE "${lib}")  # libgmpxx, libmpfr, libgmp; Boost is header-only, Threads is linked above
    target_link_libraries(gdmr_engine INTERFACE "$<INSTALL_INTERFACE:${lib}>")
  endif()
endforeach()
