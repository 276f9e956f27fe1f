#version 460
/* A disc with a dark rim, so markers read against every colour of the quality ramp. */
layout(location = 0) flat in vec4 v_colour;
layout(location = 1) in vec2 v_local;
layout(location = 0) out vec4 o_colour;

void main() {
  const float r = length(v_local);
  if (r > 1.0) discard;
  o_colour = r > 0.7 ? vec4(0.0, 0.0, 0.0, v_colour.a) : v_colour;
}
