#version 460
#extension GL_GOOGLE_include_directive : require
// Froxel apply without an atmosphere.
#include "froxel/apply_main.glsl"
