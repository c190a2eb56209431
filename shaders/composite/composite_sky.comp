#version 460
#extension GL_GOOGLE_include_directive : require
// The composite with the sky layer only (composite_main.glsl).
#define BR_SKY_LAYER
#include "composite/composite_main.glsl"
