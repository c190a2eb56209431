#version 460
#extension GL_GOOGLE_include_directive : require
// The composite with the fog layer only (composite_main.glsl).
#define BR_FOG_LAYER
#include "composite/composite_main.glsl"
