#version 460
// ColorOutput::separate: the host's colour copied to the output, which the passes after
// it composite over in place; the host's own image is only read.
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba16f, set = 0, binding = 0) readonly uniform image2D host_color;
layout(rgba16f, set = 0, binding = 1) writeonly uniform image2D output_color;

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(pixel, imageSize(output_color)))) return;
    imageStore(output_color, pixel, imageLoad(host_color, pixel));
}
