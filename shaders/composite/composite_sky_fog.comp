#version 460
#extension GL_GOOGLE_include_directive : require
// The composite with the sky and the fog layers (composite_main.glsl).
#define BR_SKY_LAYER
#define BR_FOG_LAYER
#include "composite/composite_main.glsl"
