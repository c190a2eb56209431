#version 460
#extension GL_GOOGLE_include_directive : require
// Froxel in-scatter & extinction without an atmosphere.
#include "froxel/in_scatter_main.glsl"
