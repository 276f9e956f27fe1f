/* What every drawing shader of the viewer shares: the push-constant block (mirrored by struct DrawParams in
 * mesh_renderer.cpp), typed views of device addresses, the world -> clip transform and the quality colour ramp.
 * The mesh is read straight from the engine's buffers through their device addresses: nothing is copied. */
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

#include "layout.h"

layout(push_constant) uniform DrawParams {
  uint64_t points;     /* dvec2 per vertex (GDMR_BUF_POINTS) */
  uint64_t tri_v;      /* 3 uint per triangle (GDMR_BUF_TRI_V) */
  uint64_t tri_angle;  /* float per triangle: its smallest angle in degrees (written by digest.comp) */
  uint64_t items;      /* per-instance records: subsegment edges (uvec2) or markers (struct Marker) */
  dvec2 center;        /* world point that maps to `offset` */
  vec2 scale;          /* clip units per world unit, x and y (y negative: world y points up) */
  vec2 offset;         /* clip position of `center` */
  vec2 px_to_clip;     /* 2 / framebuffer width, 2 / framebuffer height */
  float size_px;       /* line width or marker diameter in pixels */
  uint mode;           /* DRAW_MODE_* */
  vec4 colour;         /* constant colour (wireframe, segments) */
} pc;

#define DRAW_MODE_FILL 0u   /* triangles coloured by smallest angle */
#define DRAW_MODE_FLAT 1u   /* triangles (or lines) in pc.colour */

layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer Dvec2Ref { dvec2 v[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer UintRef { uint v[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer FloatRef { float v[]; };
layout(buffer_reference, std430, buffer_reference_align = 8) readonly buffer Uvec2Ref { uvec2 v[]; };

/* The subtraction is done in double so that a deep zoom into a large domain keeps its precision; only the small
 * offset from the view centre is rounded to float. */
vec2 to_clip(dvec2 p) { return vec2(p - pc.center) * pc.scale + pc.offset; }

dvec2 point(uint v) { return Dvec2Ref(pc.points).v[v]; }

/* The ramp of io/svg_writer.cpp's min_angle_colour (the CLI's pictures), so the viewer, the PNG/SVG output and the
 * legend agree: dark red at 0 degrees through yellow (30) and green (50) to blue at 60. */
vec3 angle_colour(float deg) {
  const vec3 stops[7] = vec3[7](vec3(165, 0, 38), vec3(215, 48, 39), vec3(244, 109, 67), vec3(254, 224, 139),
                                vec3(166, 217, 106), vec3(26, 152, 80), vec3(44, 123, 182));
  if (!(deg > 0.0)) return stops[0] / 255.0;
  if (deg >= 60.0) return stops[6] / 255.0;
  float u = deg / 10.0;
  int i = int(u);
  return mix(stops[i], stops[i + 1], u - float(i)) / 255.0;
}
