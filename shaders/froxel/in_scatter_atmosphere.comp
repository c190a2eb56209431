#version 460
#extension GL_GOOGLE_include_directive : require
// Froxel in-scatter & extinction with the atmosphere's aerial perspective and sky ambient.
#define BR_FROXEL_ATMOSPHERE
#include "froxel/in_scatter_main.glsl"
