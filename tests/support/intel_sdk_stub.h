/* Stand-ins for what the Intel FPGA SDK for OpenCL adds to OpenCL C, so that clang can check
 * that the Intel branch of a kernel is well-formed: `channel` declarations become program-scope
 * variables, and the channel builtins become expressions on them. Pipes, read_pipe and
 * write_pipe are OpenCL 2.0 and need no stub. */
#define channel
#define read_channel_intel(c) (c)
#define write_channel_intel(c, value) ((void)((c) = (value)))
