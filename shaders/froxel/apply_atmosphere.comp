#version 460
#extension GL_GOOGLE_include_directive : require
// Froxel apply under an atmosphere: the tail's lights through the air, the sky's ambient.
#define BR_FROXEL_ATMOSPHERE
#include "froxel/apply_main.glsl"
