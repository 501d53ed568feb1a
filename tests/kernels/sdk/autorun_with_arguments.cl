// An autorun kernel with an argument: the SDK refuses it (nothing could pass the argument), and
// so does the front end, at the kernel's line.
__attribute__((autorun))
__attribute__((max_global_work_dim(0)))
__kernel void starts_itself(__global int* restrict out) { out[0] = 1; }
