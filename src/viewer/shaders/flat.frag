#version 460
/* One colour per primitive (triangles, wireframe lines, segment quads). */
layout(location = 0) flat in vec4 v_colour;
layout(location = 0) out vec4 o_colour;

void main() { o_colour = v_colour; }
